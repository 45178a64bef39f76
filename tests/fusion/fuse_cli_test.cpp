// `hapticd fuse` as a user runs it: output CSV, the JSON metric line, exit code 2 on bad input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>

#include "tests/support/hapticd_exe.h"

namespace {

struct CmdResult {
  int code;
  std::string out;
};

CmdResult run(const std::string& args) {
  const std::string cmd = hapticd::test::hapticd_exe() + " fuse " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[512];
  while (p && std::fgets(buf, sizeof buf, p)) out += buf;
  const int st = p ? pclose(p) : -1;
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

std::string tmp(const std::string& name) { return ::testing::TempDir() + "/" + name; }

void write(const std::string& path, const std::string& s) { std::ofstream(path) << s; }

std::string log_csv(int rows, bool with_ref) {
  std::ostringstream s;
  s << "t,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z"
    << (with_ref ? ",ref_qw,ref_qx,ref_qy,ref_qz,movement" : "") << "\n";
  for (int i = 0; i < rows; ++i) {
    s << i * 0.01 << ",0,0,0,0,0,9.81," << (i % 4 == 0 ? "0,20,-40" : ",,");
    if (with_ref) s << ",1,0,0,0,1";
    s << "\n";
  }
  return s.str();
}

TEST(FuseCli, WritesQuaternionsAndMetric) {
  write(tmp("still.csv"), log_csv(300, true));
  for (const char* f : {"gn-cf", "madgwick", "ekf", "robust"}) {
    const CmdResult r = run(std::string("--filter ") + f + " --in " + tmp("still.csv") + " --out " + tmp("q.csv"));
    ASSERT_EQ(r.code, 0) << r.out;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("filter"), f);
    EXPECT_EQ(j.at("total_rmse_deg").get<double>(), 0.0) << r.out;
    EXPECT_EQ(j.at("samples").get<int>(), 300) << r.out;
    std::ifstream q(tmp("q.csv"));
    std::string header, first;
    std::getline(q, header);
    std::getline(q, first);
    EXPECT_EQ(header, "t,qw,qx,qy,qz");
    EXPECT_EQ(first.rfind("0.000000,1.000000000,", 0), 0u) << first;
  }
}

TEST(FuseCli, NoReferenceNoMetric) {
  write(tmp("noref.csv"), log_csv(50, false));
  const CmdResult r = run("--filter robust --in " + tmp("noref.csv") + " --out " + tmp("q2.csv"));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("total_rmse_deg"), std::string::npos) << r.out;
}

TEST(FuseCli, BadInputExitsTwoNamingTheLine) {
  write(tmp("bad.csv"), "t,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z\n0,0,0,0,0,0,9.8\n0.01,0,x,0,0,0,9.8\n");
  CmdResult r = run("--filter robust --in " + tmp("bad.csv") + " --out " + tmp("q3.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("bad.csv:3:3"), std::string::npos) << r.out;
  r = run("--filter nope --in " + tmp("bad.csv") + " --out " + tmp("q3.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("valid filters"), std::string::npos) << r.out;
  r = run("--filter robust --param tau=1 --in " + tmp("bad.csv") + " --out " + tmp("q3.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("valid keys"), std::string::npos) << r.out;
  r = run("--filter robust --param tau_mag_s=abc --in " + tmp("bad.csv") + " --out " + tmp("q3.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("not a finite number"), std::string::npos) << r.out;
  r = run("--filter robust --param tau_mag_s=-1 --in " + tmp("bad.csv") + " --out " + tmp("q3.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("must be ≥ 0 s"), std::string::npos) << r.out;
  r = run("--filter robust --in " + tmp("missing.csv") + " --out " + tmp("q3.csv"));
  EXPECT_EQ(r.code, 2);
}

TEST(FuseCli, InputThatIsNotAFileIsRefusedAtOnce) {
  // /dev/zero used to hang (one endless line); a directory is refused by CLI11's ExistingFile
  const CmdResult r = run("--filter robust --in /dev/zero --out " + tmp("q4.csv"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("/dev/zero: input log is a character device, not a regular file"), std::string::npos) << r.out;
}

}  // namespace
