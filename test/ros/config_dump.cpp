// Writes config/<node>.yaml from the settings structs' defaults:
//   rosrun haptic_exploration config_dump <dir>
// The config rostest checks the committed files still equal those defaults.
#include <fstream>
#include <iostream>

#include "config_specs.hpp"
#include "config_visitors.hpp"

int main(int argc, char** argv) {
  using namespace haptic_exploration::nodes;
  if (argc != 2) {
    std::cerr << "usage: config_dump <output dir>\n";
    return 2;
  }
  int status = 0;
  forEachNodeConfig(
      [&](const std::string& name, auto& settings, const std::set<std::string>& omit) {
        YamlWriter writer(omit, table3Comments());
        visitFields(writer, settings);
        const std::string path = std::string(argv[1]) + "/" + name + ".yaml";
        std::ofstream out(path);
        const std::string what =
            name == "mission_thresholds"
                ? " (loaded into ~thresholds of every node that uses them, read by\n"
                  "# haptic_exploration_mission)."
            : name == "robot"
                ? ": the robot description (frames, camera and bumper mounts), loaded into\n"
                  "# ~robot of every node that needs a robot frame and read by the simulator and\n"
                  "# haptic_exploration_mission; robot.launch's mount arguments override it.\n#"
                : " parameters (private namespace).";
        out << "# " << name << what << " Generated from the core's config structs by\n"
            << "# `rosrun haptic_exploration config_dump config`: the structs' defaults (Table 3 "
               "of the\n"
            << "# paper where it gives one) and the simulated mission's values of "
               "test/ros/config_specs.hpp.\n"
            << "# Edit freely: unknown keys are warned about and invalid values stop the node and "
               "the\n"
            << "# mission tool naming the key.\n"
            << writer.text();
        if (!out) {
          std::cerr << "cannot write " << path << "\n";
          status = 1;
        }
      });
  return status;
}
