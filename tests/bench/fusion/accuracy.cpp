// Accuracy benchmark: every filter on every BROAD trial CSV in a directory (default: the configured
// ${HAPTICD_SHARED_DIR}/data/broad), beside VQF and x-io Fusion run from PyPI in the same run
// (peers.py with ${HAPTICD_PYTHON}). Prints a per-trial table of total RMSE (deg) and the means over
// all trials and over the magnet trials (28, 29, 31, 32, 33, 35, 36), then heading/inclination means.
//   fusion_accuracy [--data DIR] [--filter NAME]... [--param NAME:KEY=VALUE]... [--no-peers] [--jobs N]
// Default parameters of every filter are the documented ones (engine/fusion/README.md).
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "engine/core/error.h"
#include "engine/fusion/imu_log.h"
#include "engine/fusion/metric.h"
#include "engine/fusion/registry.h"

using namespace hapticd;
using namespace hapticd::fusion;

namespace {

struct Result {
  double total = 0, heading = 0, incl = 0;
};

Result run(const std::string& filter, const ParamMap& params, const ImuLog& log) {
  const double dt0 = log.t_s[1] - log.t_s[0];
  auto f = make_filter(filter, params, dt0);
  RmseAccumulator acc;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const double dt = i == 0 ? dt0 : log.t_s[i] - log.t_s[i - 1];
    f.update(log.gyr_rad_s[i], log.acc_m_s2[i], log.has_mag[i] ? &log.mag_uT[i] : nullptr, dt);
    if (log.has_ref[i] && log.movement[i]) acc.add(f.q_WS(), log.ref_q_WS[i]);
  }
  return {acc.total_deg(), acc.heading_deg(), acc.inclination_deg()};
}

bool is_magnet_trial(const std::string& t) {
  static const std::set<std::string> m = {"28", "29", "31", "32", "33", "35", "36"};
  return m.count(t.substr(0, 2)) > 0;
}

// parse a line {"trial": "...", "filter": "...", "total": x, "heading": y, "inclination": z}
bool parse_peer(const char* line, std::string& trial, std::string& filter, Result& r) {
  auto str = [&](const char* key, std::string& out) {
    const char* p = std::strstr(line, key);
    if (!p) return false;
    p = std::strchr(p + std::strlen(key), '"');
    if (!p) return false;
    const char* e = std::strchr(p + 1, '"');
    if (!e) return false;
    out.assign(p + 1, e);
    return true;
  };
  auto num = [&](const char* key, double& out) {
    const char* p = std::strstr(line, key);
    if (!p) return false;
    p = std::strchr(p, ':');
    return p && std::sscanf(p + 1, "%lf", &out) == 1;
  };
  return str("\"trial\":", trial) && str("\"filter\":", filter) && num("\"total\"", r.total) &&
         num("\"heading\"", r.heading) && num("\"inclination\"", r.incl);
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = HAPTICD_BROAD_DIR;
  std::vector<std::string> filters;
  std::map<std::string, ParamMap> params;
  bool peers = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--data" && i + 1 < argc) {
      data = argv[++i];
    } else if (a == "--filter" && i + 1 < argc) {
      filters.push_back(argv[++i]);
    } else if (a == "--param" && i + 1 < argc) {
      const std::string s = argv[++i];
      const auto c = s.find(':');
      if (c == std::string::npos) {
        std::fprintf(stderr, "--param wants NAME:KEY=VALUE\n");
        return 2;
      }
      try {
        auto kv = parse_param(s.substr(c + 1));
        params[s.substr(0, c)][kv.first] = kv.second;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 2;
      }
    } else if (a == "--no-peers") {
      peers = false;
    } else {
      std::fprintf(stderr,
                   "usage: fusion_accuracy [--data DIR] [--filter NAME]... [--param NAME:KEY=VALUE]... [--no-peers]\n");
      return 2;
    }
  }
  if (filters.empty()) filters = filter_names();
  std::vector<std::string> paths;
  for (const auto& e : std::filesystem::directory_iterator(data)) {
    const std::string p = e.path().string();
    if (p.size() > 7 && p.substr(p.size() - 7) == ".csv.gz") paths.push_back(p);
  }
  std::sort(paths.begin(), paths.end());
  if (paths.empty()) {
    std::fprintf(stderr, "no *.csv.gz trials in %s\n", data.c_str());
    return 2;
  }

  std::vector<std::string> cols = filters;
  std::map<std::string, std::map<std::string, Result>> res;  // trial → filter → result
  std::vector<std::string> trials;
  if (peers) {
    const std::string cmd = std::string("'") + HAPTICD_PYTHON_EXE + "' '" + HAPTICD_PEERS_SCRIPT + "' '" + data + "'";
    FILE* p = popen(cmd.c_str(), "r");
    char line[1024];
    bool any = false;
    while (p && std::fgets(line, sizeof line, p)) {
      std::string trial, filter;
      Result r;
      if (parse_peer(line, trial, filter, r)) {
        res[trial][filter] = r;
        any = true;
      }
    }
    if (p) pclose(p);
    if (any) {
      cols.push_back("vqf");
      cols.push_back("fusion");
    } else {
      std::fprintf(stderr, "note: peers (VQF, Fusion) did not run: %s\n", cmd.c_str());
    }
  }
  for (const std::string& path : paths) {
    std::string trial = std::filesystem::path(path).filename().string();
    trial = trial.substr(0, trial.size() - 7);
    trials.push_back(trial);
    ImuLog log;
    try {
      log = read_imu_log(path);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 2;
    }
    for (const std::string& f : filters) {
      try {
        res[trial][f] = run(f, params[f], log);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 2;
      }
    }
  }

  std::printf("BROAD total RMSE (deg), %zu trials in %s\n", trials.size(), data.c_str());
  std::printf("%-46s", "trial");
  for (const auto& c : cols) std::printf(" %9s", c.c_str());
  std::printf("\n");
  std::map<std::string, Result> sum_all, sum_mag;
  int n_all = 0, n_mag = 0;
  for (const std::string& t : trials) {
    std::printf("%-46s", t.c_str());
    for (const auto& c : cols) {
      const Result& r = res[t][c];
      std::printf(" %9.2f", r.total);
      auto add = [&](Result& s) {
        s.total += r.total;
        s.heading += r.heading;
        s.incl += r.incl;
      };
      add(sum_all[c]);
      if (is_magnet_trial(t)) add(sum_mag[c]);
    }
    std::printf("\n");
    ++n_all;
    if (is_magnet_trial(t)) ++n_mag;
  }
  auto row = [&](const char* label, std::map<std::string, Result>& s, int n, double Result::*m) {
    std::printf("%-46s", label);
    for (const auto& c : cols) std::printf(" %9.2f", n > 0 ? s[c].*m / n : 0.0);
    std::printf("\n");
  };
  row("MEAN total (all)", sum_all, n_all, &Result::total);
  row("MEAN total (magnet 28,29,31,32,33,35,36)", sum_mag, n_mag, &Result::total);
  row("MEAN heading (all)", sum_all, n_all, &Result::heading);
  row("MEAN inclination (all)", sum_all, n_all, &Result::incl);
  if (sum_all.count("vqf") && sum_all.count("robust") && sum_all["vqf"].total > 0) {
    std::printf("robust / vqf mean total: all %.3f, magnet %.3f\n", sum_all["robust"].total / sum_all["vqf"].total,
                sum_mag["robust"].total / sum_mag["vqf"].total);
  }
  return 0;
}
