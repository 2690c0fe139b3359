// The command line as a user meets it: bad input fails early, names the culprit, writes nothing.
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

struct Result {
  int status;
  std::string output;
};

Result runCli(const std::string& args) {
  const std::string cmd = std::string(STYLEWALK_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  Result r{-1, ""};
  char buf[512];
  while (fgets(buf, sizeof buf, p)) r.output += buf;
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

fs::path fresh(const std::string& name) {
  const auto d = fs::temp_directory_path() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void expectRejected(const std::string& args, const std::string& needle, const fs::path& out) {
  const Result r = runCli(args);
  EXPECT_EQ(r.status, 2) << args << "\n" << r.output;  // 2: bad input
  EXPECT_NE(r.output.find(needle), std::string::npos) << "output: " << r.output;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "log.csv"));
}

}  // namespace

TEST(Cli, BadConfigValueIsNamed) {
  const auto d = fresh("stylewalk_cli_badvalue");
  std::ofstream(d / "c.toml") << "[plant]\nphysics_dt = -0.001\n";
  expectRejected("stand --duration 0.1 --config " + (d / "c.toml").string() + " --out " + (d / "out").string(),
                 "plant.physics_dt", d / "out");
}

TEST(Cli, UnknownConfigKeyIsNamed) {
  const auto d = fresh("stylewalk_cli_unknown");
  std::ofstream(d / "c.toml") << "[plant]\nfall_heigth = 0.3\n";
  expectRejected("stand --duration 0.1 --config " + (d / "c.toml").string() + " --out " + (d / "out").string(),
                 "unknown key 'plant.fall_heigth'", d / "out");
}

TEST(Cli, MissingModelFileIsNamed) {
  const auto d = fresh("stylewalk_cli_model");
  std::ofstream(d / "c.toml") << "[model]\npath = \"/nonexistent/robot.xml\"\n";
  expectRejected("stand --duration 0.1 --config " + (d / "c.toml").string() + " --out " + (d / "out").string(),
                 "/nonexistent/robot.xml", d / "out");
}

TEST(Cli, MissingConfigFileAndBadPushAreNamed) {
  const auto d = fresh("stylewalk_cli_missing");
  expectRejected("stand --config /nonexistent/c.toml --out " + (d / "out").string(), "/nonexistent/c.toml", d / "out");
  expectRejected("stand --push t=1,f=x --out " + (d / "out").string(), "f must be a finite number", d / "out");
  expectRejected("stand --push t=1,f=3,body=nose --out " + (d / "out").string(), "no body 'nose'", d / "out");
}

TEST(Cli, ShippedDefaultConfigIsValid) {
  const auto d = fresh("stylewalk_cli_default");
  const Result r = runCli("stand --duration 0.2 --config " + std::string(STYLEWALK_ROOT_DIR) +
                          "/config/default.toml --out " + (d / "out").string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(d / "out" / "summary.json"));
}

// One config file serves every subcommand: those that read the whole file accept the shipped one (the config
// is read before anything runs, so a missing input afterwards is the only error).
TEST(Cli, EverySubcommandAcceptsTheDefaultConfig) {
  const auto d = fresh("stylewalk_cli_default_all");
  const std::string config = " --config " + std::string(STYLEWALK_ROOT_DIR) + "/config/default.toml";
  const std::string clip = std::string(STYLEWALK_ROOT_DIR) + "/../shared/mocap/100style_neutral_CC-BY-4.0/Neutral_ID.bvh";
  for (const std::string& cmd : std::vector<std::string>{"retarget --no-render " + clip, "record-joints --duration 0.01",
                                "tune-kf " + (d / "missing").string()}) {
    const Result r = runCli(cmd + config + " --out " + (d / "out").string());
    EXPECT_EQ(r.output.find("unknown key"), std::string::npos) << cmd << ": " << r.output;
  }
}

TEST(Cli, StandWritesTheSummarySchema) {
  const auto d = fresh("stylewalk_cli_stand");
  const Result r = runCli("stand --duration 0.5 --push t=0.1,f=20,dur=0.1,dir=right --out " + (d / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(d / "out" / "summary.json");
  const auto s = nlohmann::json::parse(in);
  EXPECT_EQ(s["command"], "stand");
  EXPECT_FALSE(s["fell"].get<bool>());
  EXPECT_NEAR(s["sim_time_s"].get<double>(), 0.5, 1e-9);
  EXPECT_LT(s["distance_m"].get<double>(), 0.01);
  EXPECT_DOUBLE_EQ(s["pushes"][0]["dir_deg"].get<double>(), 270.0);
  for (const char* k : {"calls", "median_ms", "p99_ms", "max_ms", "deadline_misses"})
    EXPECT_TRUE(s["timing"]["control"].contains(k)) << k;
  EXPECT_TRUE(fs::exists(d / "out" / "log.csv"));
}

TEST(Cli, RenderWritesAContactSheet) {
  const auto d = fresh("stylewalk_cli_render");
  ASSERT_EQ(runCli("stand --duration 0.3 --out " + (d / "run").string()).status, 0);
  const Result r = runCli("render " + (d / "run").string() + " --fps 10 --width 160 --height 120 --no-video");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(d / "run" / "render" / "contact_sheet.png"));
  EXPECT_EQ(runCli("render " + (d / "missing").string()).status, 2);
}

TEST(Cli, WalkWritesTheSummaryOfThePlan) {
  const auto d = fresh("stylewalk_cli_walk");
  const Result r = runCli("walk --planner simple --duration 3 --out " + (d / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(d / "out" / "summary.json");
  const auto s = nlohmann::json::parse(in);
  EXPECT_EQ(s["command"], "walk");
  EXPECT_EQ(s["planner"], "simple");
  for (const char* k : {"steps", "final_base_error_m", "max_stance_slip_m", "joint_limit_violations", "ik_failures"})
    EXPECT_TRUE(s.contains(k)) << k;
  EXPECT_GT(s["timing"]["control"]["calls"].get<int>(), 1000);
  ASSERT_GE(s["footsteps"].size(), 2u);  // the first step of each foot, and the landings by 3 s
  for (const char* k : {"foot", "t_on", "yaw", "nominal", "adjusted"}) EXPECT_TRUE(s["footsteps"][0].contains(k)) << k;
  for (const char* f : {"report.md", "topview.png", "posture_torso.png", "posture_arms.png"})
    EXPECT_TRUE(fs::exists(d / "out" / f)) << f;
  fs::remove(d / "out" / "report.md");
  EXPECT_EQ(runCli("report " + (d / "out").string()).status, 0);
  EXPECT_TRUE(fs::exists(d / "out" / "report.md"));
  ASSERT_EQ(runCli("stand --duration 0.2 --out " + (d / "stand").string()).status, 0);
  expectRejected("report " + (d / "stand").string(), "not the summary of a walk", d / "none");
  EXPECT_FALSE(fs::exists(d / "stand" / "report.md"));
  EXPECT_EQ(runCli("walk --planner fancy --out " + (d / "out2").string()).status, 2);
}

TEST(Cli, WalkOnTheNetworksPlan) {
  const auto d = fresh("stylewalk_cli_walk_mann");
  // the demo's scenario file (mann, mpc); --joystick overrides its joystick
  const std::string scenario = std::string(STYLEWALK_ROOT_DIR) + "/config/scenarios/mann_walk.toml";
  const Result r = runCli("walk --config " + scenario + " --joystick forward --duration 2.5 --out " + (d / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(d / "out" / "summary.json");
  const auto s = nlohmann::json::parse(in);
  EXPECT_EQ(s["planner"], "mann");
  EXPECT_EQ(s["adjust"], "mpc");
  EXPECT_EQ(s["mann"]["spatial_scaling"], 0.6);
  EXPECT_EQ(s["mann"]["joystick"], "forward");
  EXPECT_EQ(s["mann"]["regenerations"], 4);  // at 1.5, 1.8, 2.1 and 2.4 s
  EXPECT_EQ(s["postural_rmse_rad"].size(), 26u);
  expectRejected("walk --planner mann --joystick sideways --out " + (d / "bad").string(), "sideways", d / "bad");
  std::ofstream(d / "c.toml") << "[planner]\nsource = \"dnn\"\n";
  expectRejected("walk --config " + (d / "c.toml").string() + " --out " + (d / "bad").string(), "planner.source",
                 d / "bad");
}

TEST(Cli, BadAdjustmentModeIsNamed) {
  const auto d = fresh("stylewalk_cli_adjust");
  std::ofstream(d / "c.toml") << "[adjustment]\nmode = \"fast\"\n";
  expectRejected("walk --config " + (d / "c.toml").string() + " --out " + (d / "out").string(), "adjustment.mode",
                 d / "out");
  expectRejected("walk --adjust fast --out " + (d / "out").string(), "--adjust", d / "out");
}

namespace {
nlohmann::json summaryOf(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  return nlohmann::json::parse(in);
}
}  // namespace

TEST(Cli, ConfigPushesAreValidatedByKey) {
  const auto d = fresh("stylewalk_cli_config_push");
  auto rejected = [&](const std::string& push, const std::string& needle) {
    std::ofstream(d / "c.toml") << "[[pushes]]\n" << push;
    expectRejected("stand --duration 0.1 --config " + (d / "c.toml").string() + " --out " + (d / "out").string(), needle,
                   d / "out");
  };
  rejected("t = 1.0\nforce = -5.0\n", "key 'pushes[0].force'");
  rejected("t = 1.0\nforce = 5.0\nbody = \"nose\"\n", "key 'pushes[0].body': the model has no body 'nose'");
  rejected("force = 5.0\n", "key 'pushes[0].t'");
  rejected("t = 1.0\nforce = 5.0\ndir = \"up\"\n", "key 'pushes[0].dir'");
  rejected("t = 1.0\nforce = 5.0\nstrength = 2\n", "unknown key 'pushes[0].strength'");
  rejected("t = 1.0\nforce = 5.0\n[[pushes]]\nt = 2.0\nforce = 5.0\nduration = 0\n", "key 'pushes[1].duration'");
}

TEST(Cli, ConfigPushesAndCommandLinePushesAreApplied) {
  const auto d = fresh("stylewalk_cli_config_push_run");
  std::ofstream(d / "c.toml") << "[[pushes]]\nlabel = \"A\"\nt = 0.2\nforce = 20.0\nduration = 0.1\ndir = 45\n"
                                 "body = \"r_upper_arm\"\n";
  const Result r = runCli("stand --duration 0.6 --config " + (d / "c.toml").string() +
                          " --push t=0.4,f=10,dir=right --out " + (d / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto s = summaryOf(d / "out");
  ASSERT_EQ(s["pushes"].size(), 2u);
  EXPECT_EQ(s["pushes"][0]["label"], "A");
  EXPECT_EQ(s["pushes"][0]["body"], "r_upper_arm");
  EXPECT_DOUBLE_EQ(s["pushes"][0]["dir_deg"].get<double>(), 45.0);
  EXPECT_DOUBLE_EQ(s["pushes"][1]["t_s"].get<double>(), 0.4);
  EXPECT_EQ(s["pushes"][1]["body"], "chest");
  EXPECT_TRUE(s["pushes"][0]["applied"].get<bool>());
  // the log shows each push while it acts: 20 N at 0.25 s (the config's), 10 N at 0.45 s (--push), none at 0.35 s
  std::ifstream log(d / "out" / "log.csv");
  std::string line;
  std::getline(log, line);
  std::vector<std::string> columns;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) columns.push_back(line);
  const auto fx = std::find(columns.begin(), columns.end(), "push_fx") - columns.begin();
  std::map<int, double> force;  // ms -> |push force|
  while (std::getline(log, line)) {
    std::vector<double> v;
    for (std::stringstream ss(line); std::getline(ss, line, ',');) v.push_back(std::stod(line));
    const int ms = static_cast<int>(std::lround(v[0] * 1000));
    if (ms == 250 || ms == 350 || ms == 450) force[ms] = std::hypot(v[fx], v[fx + 1]);
  }
  EXPECT_NEAR(force[250], 20.0, 1e-6);
  EXPECT_NEAR(force[350], 0.0, 1e-6);
  EXPECT_NEAR(force[450], 10.0, 1e-6);
}

TEST(Cli, ExperimentFilesAreValid) {
  // both scenario files load (every key known, pushes on existing bodies); 0.01 s of walking each
  const auto d = fresh("stylewalk_cli_experiments");
  for (const char* e : {"mpc", "rhp"}) {
    const std::string file = std::string(STYLEWALK_ROOT_DIR) + "/config/experiments/" + e + ".toml";
    const Result r = runCli("walk --config " + file + " --duration 0.01 --out " + (d / e).string());
    ASSERT_EQ(r.status, 0) << e << ": " << r.output;
    const auto s = summaryOf(d / e);
    EXPECT_EQ(s["adjust"], e);
    EXPECT_EQ(s["mann"]["spatial_scaling"], std::string(e) == "mpc" ? 0.6 : 0.7);
    EXPECT_EQ(s["mann"]["regeneration_period_s"], std::string(e) == "mpc" ? 0.3 : 0.06);
    EXPECT_EQ(s["pushes"].size(), std::string(e) == "mpc" ? 3u : 2u);
    EXPECT_EQ(s["plan_end_time_s"], 40.0);
  }
  // --retime-push moves one labelled push of the file (tools/push_sweep.py)
  const std::string mpc = std::string(STYLEWALK_ROOT_DIR) + "/config/experiments/mpc.toml";
  const Result r = runCli("walk --config " + mpc + " --duration 0.01 --retime-push B=20.7 --out " + (d / "B").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto s = summaryOf(d / "B");
  EXPECT_EQ(s["pushes"][0]["t_s"], 10.0);
  EXPECT_EQ(s["pushes"][1]["t_s"], 20.7);
  expectRejected("walk --config " + mpc + " --retime-push Z=3 --out " + (d / "Z").string(), "no push labelled 'Z'",
                 d / "Z");
}

TEST(Cli, DemoWritesSummaryReportAndFigures) {
  const auto d = fresh("stylewalk_cli_demo");
  const Result r = runCli("demo --duration 3 --out " + (d / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto s = summaryOf(d / "out");
  EXPECT_EQ(s["command"], "demo");
  EXPECT_EQ(s["experiment"], "mpc");
  EXPECT_EQ(s["adjust"], "mpc");
  EXPECT_EQ(s["joint_velocity_source"], "kalman");
  EXPECT_TRUE(s["kalman_tuning"]["history"].is_string());
  EXPECT_FALSE(s["realtime"].get<bool>());
  for (const char* k : {"fell", "fall_time_s", "distance_m", "max_step_adjustment_m", "postural_rmse_rad", "pushes"})
    EXPECT_TRUE(s.contains(k)) << k;
  ASSERT_EQ(s["pushes"].size(), 3u);
  for (const char* layer : {"control", "adjustment", "generation"}) {
    EXPECT_TRUE(s["deadline_misses"][layer].is_number_integer()) << layer;
    EXPECT_GT(s["timing"][layer]["calls"].get<int>(), 0) << layer;
  }
  EXPECT_EQ(s["pushes"][0]["label"], "A");
  EXPECT_FALSE(s["pushes"][0]["applied"].get<bool>());  // at 10 s, after these 3 s
  for (const char* f : {"report.md", "topview.png", "posture_torso.png", "posture_arms.png", "kf_ga.png", "log.csv"})
    EXPECT_TRUE(fs::exists(d / "out" / f)) << f;
  std::ifstream in(d / "out" / "report.md");
  const std::string md((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(md.find(s["fell"].get<bool>() ? "The robot fell at" : "The robot did not fall"), std::string::npos) << md;
  EXPECT_NE(md.find("push A (50 N on r_shoulder_2 at 10.00 s) was never applied"), std::string::npos) << md;
  EXPECT_NE(md.find("kf_ga.png"), std::string::npos);
  EXPECT_NE(md.find("deadline misses"), std::string::npos);
  expectRejected("demo --experiment walk --out " + (d / "bad").string(), "--experiment", d / "bad");
}

// The paper's two experiments, the whole 40 s of each (lockstep, about 10 s each): no fall, every push
// survived (mpc: with the measured CoM position, velocity and angular momentum fed back, as in the paper), a step
// adjusted >= 2 cm towards a push (mpc: C, as in the paper, not B; rhp: push 2), and the upper body following the
// network's posture
TEST(Cli, BothExperimentsWalkSurviveTheirPushesAndStepTowardsThem) {
  const auto d = fresh("stylewalk_cli_experiment_runs");
  for (const char* e : {"mpc", "rhp"}) {
    const Result r = runCli(std::string("demo --experiment ") + e + " --out " + (d / e).string());
    ASSERT_EQ(r.status, 0) << e << ": " << r.output;
    const auto s = summaryOf(d / e);
    EXPECT_FALSE(s["fell"].get<bool>()) << e;
    EXPECT_GE(s["sim_time_s"].get<double>(), 40.0 - 1e-6) << e;
    if (std::string(e) == "mpc") {  // the paper's closed loop: position, velocity and angular momentum fed back
      EXPECT_EQ(s["mpc_feedback"]["gains"], nlohmann::json({1.0, 1.0, 1.0}));
      EXPECT_EQ(s["joint_velocity_source"], "kalman");
    }
    double towards = -1;
    std::vector<std::string> labels;
    for (const auto& p : s["pushes"]) {
      EXPECT_TRUE(p["survived"].get<bool>()) << e << " push " << p["label"];
      labels.push_back(p["label"].get<std::string>());
      towards = std::max(towards, p["next_step"]["towards_push_m"].get<double>());
    }
    const std::vector<std::string> expected = std::string(e) == "mpc" ? std::vector<std::string>{"A", "B", "C"}
                                                                        : std::vector<std::string>{"1", "2"};
    EXPECT_EQ(labels, expected) << e << ": every push of the experiment, each by its label";
    EXPECT_GE(towards, 0.02) << e;
    // rad; measured: arms and neck <= 0.12, torso <= 0.15 (rhp's pitch)
    for (const char* j : {"l_shoulder_pitch", "r_shoulder_pitch", "l_elbow", "r_elbow", "neck_pitch"})
      EXPECT_LT(s["postural_rmse_rad"][j].get<double>(), 0.15) << e << " " << j;
    for (const char* j : {"torso_pitch", "torso_roll", "torso_yaw"})
      EXPECT_LT(s["postural_rmse_rad"][j].get<double>(), 0.2) << e << " " << j;
  }
}

TEST(Cli, RealtimeWalkReportsItsPacingAndDeadlines) {
  // paced to the wall clock, the NMPC in its own thread: runs, and says so; no assertion on the timing itself
  const auto d = fresh("stylewalk_cli_realtime");
  const std::string scenario = std::string(STYLEWALK_ROOT_DIR) + "/config/scenarios/mann_walk.toml";
  const Result r = runCli("walk --config " + scenario + " --duration 2 --realtime --out " + (d / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto s = summaryOf(d / "out");
  EXPECT_TRUE(s["realtime"].get<bool>());
  EXPECT_TRUE(s["realtime_factor"].is_number());
  EXPECT_TRUE(s["realtime_lag"].contains("late_ticks"));
  // the control loop's SCHED_FIFO priority, or null where the system refused it (not root, RLIMIT_RTPRIO 0)
  const auto& fifo = s["realtime_lag"]["control_thread_fifo_priority"];
  EXPECT_TRUE(fifo.is_null() || fifo.get<int>() == 40) << fifo;
  const bool allowed = [] {  // may this process take SCHED_FIFO 40? (then the run's thread got it too)
    int policy = SCHED_OTHER;
    sched_param old{};
    pthread_getschedparam(pthread_self(), &policy, &old);
    const sched_param p{40};
    const bool ok = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0;
    if (ok) pthread_setschedparam(pthread_self(), policy, &old);
    return ok;
  }();
  EXPECT_EQ(fifo.is_null(), !allowed) << fifo;
  for (const char* layer : {"control", "adjustment", "generation"})
    EXPECT_TRUE(s["deadline_misses"][layer].is_number_integer()) << layer;
  EXPECT_GT(s["timing"]["adjustment"]["calls"].get<int>(), 0);  // solves came back from the NMPC's thread
  EXPECT_NEAR(s["sim_time_s"].get<double>(), 2.0, 1e-6);
}

TEST(Cli, LockstepRunsAreDeterministic) {
  // the MANN's thread and the NMPC do not make a lockstep run depend on timing: two runs, the same numbers
  const auto d = fresh("stylewalk_cli_determinism");
  const std::string scenario = std::string(STYLEWALK_ROOT_DIR) + "/config/scenarios/mann_walk.toml";
  nlohmann::json s[2];
  for (int k = 0; k < 2; ++k) {
    const fs::path out = d / ("run" + std::to_string(k));
    ASSERT_EQ(runCli("walk --config " + scenario + " --duration 2.5 --out " + out.string()).status, 0);
    s[k] = summaryOf(out);
    for (const char* wall : {"wall_time_s", "realtime_factor", "timing", "deadline_misses"}) s[k].erase(wall);
  }
  EXPECT_GT(s[0]["mann"]["regenerations"].get<int>(), 1);
  EXPECT_EQ(s[0].dump(), s[1].dump());
}

// Exit codes: 0 for success (--help, --version), 2 for bad input, named: unknown subcommands and options too.
TEST(Cli, ExitCodesSayWhatWentWrong) {
  EXPECT_EQ(runCli("--help").status, 0);
  const Result version = runCli("--version");
  EXPECT_EQ(version.status, 0);
  EXPECT_EQ(version.output.rfind("stylewalk ", 0), 0u) << version.output;
  const auto d = fresh("stylewalk_cli_exit");
  expectRejected("strut --out " + (d / "out").string(), "strut", d / "out");
  expectRejected("stand --speed 3 --out " + (d / "out").string(), "--speed", d / "out");
}

// Non-finite numbers are bad input wherever they come in: options, push specs, joystick schedules.
TEST(Cli, NonFiniteNumbersAreNamed) {
  const auto d = fresh("stylewalk_cli_nonfinite");
  const std::string out = " --out " + (d / "out").string();
  expectRejected("stand --duration nan" + out, "--duration", d / "out");
  expectRejected("stand --duration inf" + out, "--duration", d / "out");
  expectRejected("walk --log-rate nan" + out, "--log-rate", d / "out");
  expectRejected("generate --duration nan --no-render" + out, "--duration", d / "out");
  // out of range: longer than a day of simulated or generated time
  expectRejected("walk --duration 1e9" + out, "--duration", d / "out");
  expectRejected("generate --duration 1e300 --no-render" + out, "--duration", d / "out");
  expectRejected("stand --push t=nan,f=30,dur=0.1,dir=left" + out, "t must be a finite number", d / "out");
  expectRejected("stand --push t=1,f=inf,dur=0.1,dir=left" + out, "f must be a finite number", d / "out");
  expectRejected("stand --push t=1,f=30,dur=0.1,dir=nan" + out, "dir must be a finite number", d / "out");
  for (const char* command : {"t = nan\npreset = \"forward\"", "t = 1\nramp = nan\npreset = \"forward\"",
                              "t = 1\nmotion = [nan, 0]"}) {
    std::ofstream(d / "schedule.toml") << "[[command]]\n" << command << "\n";
    expectRejected("walk --planner mann --joystick " + (d / "schedule.toml").string() + out, "command 0", d / "out");
  }
}

namespace {
// Starts `args` in the background, sends SIGINT after `after_s` and returns the exit status.
int interrupted(const std::string& args, double after_s) {
  const std::string cmd = std::string(STYLEWALK_BINARY) + " " + args + " > /dev/null 2>&1 & pid=$!; sleep " +
                          std::to_string(after_s) + "; kill -INT $pid; wait $pid";
  const int st = std::system(("bash -c '" + cmd + "'").c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}
}  // namespace

// Ctrl-C ends a run cleanly: a walk keeps its log and a summary marked "interrupted" that `report` accepts;
// other commands leave no temporary file. The exit status is 128 + SIGINT.
TEST(Cli, InterruptedRunsLeaveAValidRunOrNothing) {
  const auto d = fresh("stylewalk_cli_interrupt");
  EXPECT_EQ(interrupted("walk --planner mann --duration 120 --out " + (d / "walk").string(), 4), 130);
  const auto s = nlohmann::json::parse(std::ifstream(d / "walk" / "summary.json"));
  ASSERT_TRUE(s.contains("interrupted")) << s.dump();
  EXPECT_EQ(s["interrupted"]["signal"], 2);
  EXPECT_LT(s["sim_time_s"].get<double>(), 120.0);
  EXPECT_FALSE(fs::exists(d / "walk" / "log.csv.tmp"));
  EXPECT_EQ(runCli("report " + (d / "walk").string()).status, 0);
  EXPECT_EQ(interrupted("generate --no-render --joystick random:1 --duration 3000 --out " + (d / "gen").string(), 3), 130);
  EXPECT_FALSE(fs::exists(d / "gen" / "log.csv.tmp"));
  EXPECT_FALSE(fs::exists(d / "gen" / "log.csv"));
  EXPECT_FALSE(fs::exists(d / "gen" / "summary.json"));
}

// The push map on a small grid: each cell's figure is the largest force below which every tested force was
// survived, a rerun after losing cases runs only those and writes the same sweep.csv, and bad grids are bad input.
TEST(Cli, SweepFindsTheLargestSurvivedPushPerCellAndARerunResumes) {
  const auto d = fresh("stylewalk_cli_sweep");
  const fs::path out = d / "map";
  const std::string grid =
      " --adjust none --directions 0,90 --phases 2 --max-force 60 --force-step 30 --steady 4 --jobs 2";
  const Result first = runCli("sweep --out " + out.string() + grid);
  ASSERT_EQ(first.status, 0) << first.output;
  std::ifstream in(out / "sweep.csv");
  std::string line, csv;
  std::getline(in, line);
  EXPECT_EQ(line, "mode,direction_deg,phase,t_s,max_force_n,impulse_ns");
  int cells = 0;
  while (std::getline(in, line)) {
    ++cells;
    std::stringstream s(line);
    std::vector<std::string> f;
    for (std::string x; std::getline(s, x, ',');) f.push_back(x);
    ASSERT_EQ(f.size(), 6u) << line;
    const double force = std::stod(f[4]);
    EXPECT_NEAR(std::stod(f[5]), 0.2 * force, 1e-9);
    // every force up to the cell's figure was survived, the next one on the grid was not
    for (int tested = 30; tested <= 60; tested += 30) {
      const fs::path c = out / "cases" /
                         ("none_d" + f[1] + "_p" + f[2] + "_f" + std::to_string(tested) + ".json");
      if (tested <= force) {
        ASSERT_TRUE(fs::exists(c)) << c;
        EXPECT_TRUE(nlohmann::json::parse(std::ifstream(c))["survived"].get<bool>()) << c;
      } else if (tested == force + 30) {
        ASSERT_TRUE(fs::exists(c)) << c;
        EXPECT_FALSE(nlohmann::json::parse(std::ifstream(c))["survived"].get<bool>()) << c;
      } else {
        EXPECT_FALSE(fs::exists(c)) << c;  // not tested: a smaller force already fell
      }
    }
  }
  EXPECT_EQ(cells, 4);
  EXPECT_TRUE(fs::exists(out / "map.png"));
  EXPECT_TRUE(fs::exists(out / "report.md"));
  // a sweep that lost two finished cases (killed before writing them) reruns those two only, with the same map
  const std::string before = [&] { std::stringstream s; s << std::ifstream(out / "sweep.csv").rdbuf(); return s.str(); }();
  int removed = 0;
  for (const auto& e : fs::directory_iterator(out / "cases"))
    if (removed < 2 && e.path().extension() == ".json") fs::remove(e.path()), ++removed;
  fs::remove(out / "sweep.csv");
  const Result rerun = runCli("sweep --out " + out.string() + grid);
  ASSERT_EQ(rerun.status, 0) << rerun.output;
  EXPECT_NE(rerun.output.find(" 2 walks run"), std::string::npos) << rerun.output;
  std::stringstream after;
  after << std::ifstream(out / "sweep.csv").rdbuf();
  EXPECT_EQ(after.str(), before);
  // killed halfway (SIGTERM while its walks run, which end with it) and rerun: the same map, from what was kept
  const fs::path killed = d / "killed";
  const std::string start = std::string(STYLEWALK_BINARY) + " sweep --out " + killed.string() + grid;
  std::system(("bash -c '" + start + " > /dev/null 2>&1 & pid=$!; for i in $(seq 300); do "
               "[ $(ls " + (killed / "cases").string() + "/*.json 2>/dev/null | wc -l) -ge 3 ] && break; sleep 0.1; done; "
               "kill -TERM $pid; wait $pid'").c_str());
  EXPECT_FALSE(fs::exists(killed / "sweep.csv"));
  const Result resumed = runCli("sweep --out " + killed.string() + grid);
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  EXPECT_EQ(resumed.output.find(" 0 reused"), std::string::npos) << resumed.output;  // it kept what had finished
  std::stringstream resumed_csv;
  resumed_csv << std::ifstream(killed / "sweep.csv").rdbuf();
  EXPECT_EQ(resumed_csv.str(), before);
  // two MPI ranks share the cells; rank 0 writes the same map (CI runs as root: OpenMPI must be told it may)
  const std::string mpirun = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun -np 2 --oversubscribe ";
  const fs::path ranks = d / "ranks";
  const std::string cmd = mpirun + STYLEWALK_BINARY + " sweep --out " + ranks.string() + grid + " > " +
                          (d / "mpi.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << [&] { std::stringstream s; s << std::ifstream(d / "mpi.txt").rdbuf(); return s.str(); }();
  std::stringstream ranks_csv;
  ranks_csv << std::ifstream(ranks / "sweep.csv").rdbuf();
  EXPECT_EQ(ranks_csv.str(), before);
  expectRejected("sweep --out " + (d / "bad").string() + " --max-force 20 --force-step 50", "--force-step", d / "bad");
  expectRejected("sweep --out " + (d / "bad").string() + " --adjust fast", "--adjust", d / "bad");
  EXPECT_FALSE(fs::exists(d / "bad" / "sweep.csv"));
}
