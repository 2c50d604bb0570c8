#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/mission_cli.hpp"
#include "common/tool_common.hpp"
#include "haptic_exploration/common/yaml_config.hpp"

namespace haptic_exploration::tools {
namespace {

CommandLine parse(std::vector<const char*> args) {
  args.insert(args.begin(), "tool");
  return CommandLine(static_cast<int>(args.size()), args.data(), {"out", "seed", "mode"},
                     {"help", "verbose"});
}

TEST(CommandLine, ReadsValuesFlagsAndInlineValues) {
  const auto cl = parse({"--out", "dir", "--seed=7", "--verbose"});
  EXPECT_EQ(cl.required("out"), "dir");
  EXPECT_EQ(cl.integer("seed", 0), 7);
  EXPECT_TRUE(cl.flag("verbose"));
  EXPECT_FALSE(cl.flag("help"));
  EXPECT_EQ(cl.value("mode", "proposed"), "proposed");
}

TEST(CommandLine, RejectsUnknownMissingAndRepeatedOptions) {
  EXPECT_THROW(parse({"--bogus", "1"}), UsageError);
  EXPECT_THROW(parse({"--out"}), UsageError);
  EXPECT_THROW(parse({"--out", "a", "--out", "b"}), UsageError);
  EXPECT_THROW(parse({"positional"}), UsageError);
  EXPECT_THROW(parse({"--verbose=yes"}), UsageError);
}

TEST(CommandLine, NumbersMustParseCompletely) {
  EXPECT_THROW(parse({"--seed", "12abc"}).integer("seed", 0), UsageError);
  EXPECT_THROW(parse({"--seed", "nan"}).number("seed", 0), UsageError);
  EXPECT_DOUBLE_EQ(parse({"--seed", "2.5"}).number("seed", 0), 2.5);
  try {
    parse({}).required("out");
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--out"), std::string::npos);
  }
}

TEST(SplitList, TrimsAndDropsEmptyItems) {
  EXPECT_EQ(splitList(" A, B ,,C "), (std::vector<std::string>{"A", "B", "C"}));
  EXPECT_TRUE(splitList("").empty());
}

// ---- haptic_exploration_mission's command line (common/mission_cli.hpp) ----

MissionCommand mission(std::vector<const char*> args) {
  args.insert(args.begin(), "haptic_exploration_mission");
  return parseMissionCommand(static_cast<int>(args.size()), args.data());
}

std::string usageErrorOf(std::vector<const char*> args) {
  try {
    mission(std::move(args));
  } catch (const UsageError& e) {
    return e.what();
  }
  return {};
}

TEST(MissionCommandLine, TheDesignsCallRunsTheModeSeedAndDescriptorGiven) {
  const MissionCommand c =
      mission({"--world", "arena_indoor", "--mode", "frontier", "--seed", "7", "--descriptor",
               "hist", "--max-sim-time", "120", "--out", "dir"});
  EXPECT_FALSE(c.help);
  EXPECT_EQ(c.params.world, "arena_indoor");
  EXPECT_EQ(c.params.mode, ExplorationMode::kFrontier);
  EXPECT_EQ(c.params.seed, 7u);
  EXPECT_EQ(c.params.max_sim_time_s, 120.0);
  EXPECT_EQ(c.out, "dir");
  EXPECT_EQ(c.params.explorer.terrain.predictor.descriptor, DescriptorKind::kHistogram);
  EXPECT_EQ(c.params.explorer.terrain.predictor.gp.lengthscale, 0.4);  // Table 3 for A^hist
  EXPECT_EQ(mission({"--mode", "baseline", "--out", "d"}).params.mode, ExplorationMode::kBaseline);
  EXPECT_EQ(mission({"--out", "d"}).params.mode, ExplorationMode::kProposed);
  EXPECT_TRUE(mission({"--help"}).help);
}

TEST(MissionCommandLine, TheDescriptorDefaultsToAbAndToHistOutdoors) {
  const auto descriptor = [](std::vector<const char*> args) {
    args.push_back("--out");
    args.push_back("d");
    const ForcePredictorParams p = mission(args).params.explorer.terrain.predictor;
    return std::make_pair(p.descriptor, p.gp.lengthscale);
  };
  EXPECT_EQ(descriptor({"--world", "arena_indoor"}), std::make_pair(DescriptorKind::kAb, 1.0));
  EXPECT_EQ(descriptor({"--world", "outdoor_terrains"}),
            std::make_pair(DescriptorKind::kHistogram, 0.4));  // Sec. 5.3
  EXPECT_EQ(descriptor({"--world", "worlds/outdoor_terrains.yaml"}),
            std::make_pair(DescriptorKind::kHistogram, 0.4));
  EXPECT_EQ(descriptor({"--world", "outdoor_terrains", "--descriptor", "ab"}),
            std::make_pair(DescriptorKind::kAb, 1.0));
  EXPECT_EQ(defaultDescriptor("arena_indoor"), DescriptorKind::kAb);
  EXPECT_STREQ(descriptorName(DescriptorKind::kHistogram), "hist");
}

TEST(MissionCommandLine, TheCalibrationIsTable4IndoorsAndTheOutdoorCubicOutdoors) {
  const auto params = [](const char* world) {
    return mission({"--world", world, "--out", "d"}).params;
  };
  const MissionParams arena = params("arena_indoor");
  EXPECT_EQ(arena.calibration, BumperCalibrationParams{});  // Table 4
  EXPECT_EQ(arena.explorer.terrain.max_training_force_N, kDefaultMaxTrainingForceN);
  const MissionParams outdoor = params("outdoor_terrains");
  EXPECT_EQ(outdoor.calibration.kind, "polynomial");  // Fig. 13
  EXPECT_NEAR(outdoor.explorer.terrain.max_training_force_N, outdoor.calibration.forces_N.back(),
              0.005);  // the cubic's last pair
  EXPECT_EQ(params("worlds/outdoor_terrains.yaml").calibration, outdoor.calibration);
  EXPECT_EQ(defaultCalibrationFile("arena_indoor", "/pkg/config"), "");
  EXPECT_EQ(defaultCalibrationFile("outdoor_terrains", "/pkg/config"),
            "/pkg/config/calibration/outdoor_terrains.yaml");
  // A config's own calibration is kept in any world, with its clamp.
  MissionConfig own;
  own.calibration.forces_N.back() = 50.0;
  MissionConfig chosen = own;
  chooseCalibration(chosen, "outdoor_terrains", defaultConfigPath());
  EXPECT_EQ(chosen.calibration, own.calibration);
  EXPECT_EQ(chosen.explorer.terrain.max_training_force_N, kDefaultMaxTrainingForceN);
  // A world file that cannot be read is a config error, not Table 4.
  MissionConfig table4;
  EXPECT_THROW(chooseCalibration(table4, "outdoor_terrains", "/nonexistent"), ConfigError);
}

TEST(MissionCommandLine, AConfigsOwnLengthscaleIsKeptAndItsHistDescriptorChosen) {
  ForcePredictorParams p;  // ab with Table 3's 1: follows the descriptor chosen
  chooseDescriptor(p, DescriptorKind::kHistogram, "arena_indoor");
  EXPECT_EQ(p.descriptor, DescriptorKind::kHistogram);
  EXPECT_EQ(p.gp.lengthscale, 0.4);
  p = {};
  p.gp.lengthscale = 0.7;  // set on purpose
  chooseDescriptor(p, DescriptorKind::kHistogram, "arena_indoor");
  EXPECT_EQ(p.gp.lengthscale, 0.7);
  p = ForcePredictorParams::histogram();  // the config chose A^hist
  chooseDescriptor(p, std::nullopt, "arena_indoor");
  EXPECT_EQ(p.descriptor, DescriptorKind::kHistogram);
  EXPECT_EQ(p.gp.lengthscale, 0.4);
  chooseDescriptor(p, DescriptorKind::kAb, "arena_indoor");  // the flag wins
  EXPECT_EQ(p.descriptor, DescriptorKind::kAb);
  EXPECT_EQ(p.gp.lengthscale, 1.0);

  // Through --config: one file setting l_exp 0.7.
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("he_cli_test_" + std::to_string(::getpid()) + ".yaml"))
                               .string();
  std::ofstream(path) << "explorer:\n  explorer:\n    terrain:\n      predictor:\n"
                         "        gp:\n          lengthscale: 0.7\n";
  const MissionCommand c =
      mission({"--config", path.c_str(), "--descriptor", "hist", "--out", "d"});
  std::filesystem::remove(path);
  EXPECT_EQ(c.params.explorer.terrain.predictor.descriptor, DescriptorKind::kHistogram);
  EXPECT_EQ(c.params.explorer.terrain.predictor.gp.lengthscale, 0.7);
}

TEST(MissionCommandLine, BadValuesNameTheirFlag) {
  EXPECT_NE(usageErrorOf({"--descriptor", "rgb", "--out", "d"}).find("--descriptor"),
            std::string::npos);
  EXPECT_NE(usageErrorOf({"--mode", "random", "--out", "d"}).find("--mode"), std::string::npos);
  EXPECT_NE(usageErrorOf({"--mode", "frontier"}).find("--out"), std::string::npos);
  EXPECT_NE(usageErrorOf({"--seed", "-1", "--out", "d"}).find("--seed"), std::string::npos);
  EXPECT_NE(usageErrorOf({"--max-sim-time", "0", "--out", "d"}).find("--max-sim-time"),
            std::string::npos);
  EXPECT_NE(usageErrorOf({"--frontier", "--out", "d"}).find("--frontier"), std::string::npos);
  EXPECT_THROW(mission({"--config", "/nonexistent/he_config.yaml", "--out", "d"}), ConfigError);
}

#ifdef HAPTIC_EXPLORATION_MISSION_TOOL
struct ToolRun {
  int status = -1;
  std::string output;  // stdout and stderr
};

ToolRun runProgram(const std::string& program, const std::string& args) {
  const std::string command = "'" + program + "' " + args + " 2>&1";
  ToolRun run;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) {
    run.output.append(buffer, n);
  }
  const int status = ::pclose(pipe);
  run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

ToolRun runTool(const std::string& args) {
  return runProgram(HAPTIC_EXPLORATION_MISSION_TOOL, args);
}

// The installed tool as outside scripts call it: bad usage and a bad config exit 2, naming the
// flag, or the file and the key.
TEST(MissionTool, ExitCodesAndMessagesNameWhatIsWrong) {
  const ToolRun help = runTool("--help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.output.find("--mode          proposed"), std::string::npos) << help.output;
  EXPECT_NE(help.output.find("frontier"), std::string::npos);
  EXPECT_NE(help.output.find("--descriptor"), std::string::npos);
  EXPECT_NE(help.output.find("finished_unprobeable"), std::string::npos);

  const ToolRun descriptor = runTool(
      "--world arena_indoor --mode proposed --seed 1 "
      "--descriptor rgb --out /tmp/he_unused");
  EXPECT_EQ(descriptor.status, 2);
  EXPECT_NE(descriptor.output.find("--descriptor must be 'ab' or 'hist', got 'rgb'"),
            std::string::npos)
      << descriptor.output;
  const ToolRun mode = runTool("--mode explore_lite --out /tmp/he_unused");
  EXPECT_EQ(mode.status, 2);
  EXPECT_NE(mode.output.find("--mode must be"), std::string::npos) << mode.output;

  const std::string path = (std::filesystem::temp_directory_path() /
                            ("he_tool_test_" + std::to_string(::getpid()) + ".yaml"))
                               .string();
  std::ofstream(path) << "explorer:\n  explorer:\n    frontier:\n      gain_scale: -1\n";
  const ToolRun config = runTool("--config '" + path + "' --mode frontier --out /tmp/he_unused");
  std::filesystem::remove(path);
  EXPECT_EQ(config.status, 2);
  EXPECT_NE(config.output.find(path), std::string::npos) << config.output;
  EXPECT_NE(config.output.find("gain_scale"), std::string::npos) << config.output;

  // A world beyond a budget is input the tool refuses before building anything: exit 2, the key
  // and the limit named.
  const std::string world = (std::filesystem::temp_directory_path() /
                             ("he_tool_world_" + std::to_string(::getpid()) + ".yaml"))
                                .string();
  std::ofstream(world) << "name: huge\n"
                          "ground: {size_m: 131070.0, color_rgb: [150, 150, 145]}\n"
                          "robot_start: {position_m: [0.0, 0.0], yaw_deg: 0.0}\n"
                          "objects: []\n";
  const ToolRun huge = runTool("--world '" + world + "' --out /tmp/he_unused");
  std::filesystem::remove(world);
  EXPECT_EQ(huge.status, 2) << huge.output;
  EXPECT_NE(huge.output.find("ground.size_m"), std::string::npos) << huge.output;
  EXPECT_NE(huge.output.find("kMaxGroundSize_m"), std::string::npos) << huge.output;
}

// An option given twice is refused by every tool (which of the two did the caller mean?),
// before anything is read or run: exit 2 naming the option.
TEST(Tools, RefuseAnOptionGivenTwice) {
  const ToolRun mission = runTool("--seed 1 --out /tmp/he_unused --seed 2");
  EXPECT_EQ(mission.status, 2) << mission.output;
  EXPECT_NE(mission.output.find("option --seed given twice"), std::string::npos) << mission.output;
  const ToolRun inline_value = runTool("--out=/tmp/he_unused --out /tmp/he_other");
  EXPECT_EQ(inline_value.status, 2) << inline_value.output;
  EXPECT_NE(inline_value.output.find("option --out given twice"), std::string::npos)
      << inline_value.output;
#ifdef HAPTIC_EXPLORATION_REPLAY_TOOL
  const ToolRun replay = runProgram(HAPTIC_EXPLORATION_REPLAY_TOOL,
                                    "--dataset /nonexistent.csv --sequence a,b --seed 1 --seed 2");
  EXPECT_EQ(replay.status, 2) << replay.output;
  EXPECT_NE(replay.output.find("option --seed given twice"), std::string::npos) << replay.output;
#endif
#ifdef HAPTIC_EXPLORATION_MAP_DEMO_TOOL
  const ToolRun demo =
      runProgram(HAPTIC_EXPLORATION_MAP_DEMO_TOOL, "--out /tmp/he_unused --frames 2 --frames 3");
  EXPECT_EQ(demo.status, 2) << demo.output;
  EXPECT_NE(demo.output.find("option --frames given twice"), std::string::npos) << demo.output;
#endif
}
#endif

}  // namespace
}  // namespace haptic_exploration::tools
