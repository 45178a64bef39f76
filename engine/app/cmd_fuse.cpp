// hapticd fuse: run one orientation filter over a single-sensor IMU log (the BROAD CSV format, see
// engine/fusion/README.md), write t,qw,qx,qy,qz (sensor → ENU), and print the BROAD error metric as one
// JSON line when the log has reference columns.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/core/error.h"
#include "engine/fusion/imu_log.h"
#include "engine/fusion/metric.h"
#include "engine/fusion/registry.h"

namespace {

struct FuseOptions {
  std::string filter = "robust";
  std::string in, out;
  std::vector<std::string> params;
};

double round4(double v) { return std::round(v * 1e4) / 1e4; }  // the metric's printed precision

void run_fuse(const FuseOptions& o) {
  using namespace hapticd;
  using namespace hapticd::fusion;
  ParamMap params;
  for (const std::string& kv : o.params) {
    auto [k, v] = parse_param(kv);
    params[k] = v;
  }
  (void)make_filter_model(o.filter, params, 0.01);  // the keys (they depend on --filter) before the file
  const ImuLog log = read_imu_log(o.in);
  std::vector<double> dts;
  for (std::size_t i = 1; i < log.size(); ++i) dts.push_back(log.t_s[i] - log.t_s[i - 1]);
  std::nth_element(dts.begin(), dts.begin() + static_cast<long>(dts.size() / 2), dts.end());
  const double nominal_dt = dts[dts.size() / 2];
  Filter filter = make_filter(o.filter, params, nominal_dt);

  std::unique_ptr<FILE, int (*)(FILE*)> out(std::fopen(o.out.c_str(), "w"), &std::fclose);
  if (!out) throw InputError(SourceLocation{o.out, 0, 0}, "cannot open output file for writing");
  std::fprintf(out.get(), "t,qw,qx,qy,qz\n");
  RmseAccumulator acc;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const double dt = i == 0 ? nominal_dt : log.t_s[i] - log.t_s[i - 1];
    filter.update(log.gyr_rad_s[i], log.acc_m_s2[i], log.has_mag[i] ? &log.mag_uT[i] : nullptr, dt);
    const Quat q = filter.q_WS();
    std::fprintf(out.get(), "%.6f,%.9f,%.9f,%.9f,%.9f\n", log.t_s[i], q.w(), q.x(), q.y(), q.z());
    if (log.has_ref[i] && log.movement[i]) acc.add(q, log.ref_q_WS[i]);
  }
  if (std::ferror(out.get())) throw RuntimeFailure("write failed: " + o.out);
  if (log.has_ref_column) {
    nlohmann::ordered_json j;
    j["filter"] = o.filter;
    j["total_rmse_deg"] = round4(acc.total_deg());
    j["heading_rmse_deg"] = round4(acc.heading_deg());
    j["inclination_rmse_deg"] = round4(acc.inclination_deg());
    j["samples"] = acc.samples();
    std::cout << j.dump() << "\n";
  }
}

}  // namespace

namespace hapticd {

void add_fuse_command(CLI::App& app) {
  auto opts = std::make_shared<FuseOptions>();
  std::string names;
  for (const auto& n : hapticd::fusion::filter_names()) names += (names.empty() ? "" : ", ") + n;
  const CLI::Validator filter_name(
      [](std::string& s) { return fusion::find_filter(s) ? std::string() : fusion::unknown_filter_message(s); },
      "FILTER");
  const CLI::Validator key_value(
      [](std::string& s) {
        try {
          (void)fusion::parse_param(s);
          return std::string();
        } catch (const InputError& e) {
          return std::string(e.what());
        }
      },
      "KEY=VALUE");
  CLI::App* cmd = app.add_subcommand("fuse", "Run an orientation filter over a single-sensor IMU log (CSV or CSV.gz)");
  cmd->add_option("--filter", opts->filter, "filter: " + names)->capture_default_str()->check(filter_name);
  cmd->add_option("--in", opts->in, "input log (BROAD single-sensor CSV, optionally .gz)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", opts->out, "output CSV: t,qw,qx,qy,qz (sensor to ENU)")->required();
  cmd->add_option("--param", opts->params, "filter parameter KEY=VALUE (repeatable; see engine/fusion/README.md)")
      ->check(key_value);
  cmd->callback([opts]() { run_fuse(*opts); });
}

}  // namespace hapticd
