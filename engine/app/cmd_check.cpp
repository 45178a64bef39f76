// hapticd check SCENE: parse and validate a scene file, print a summary (exit 0) or every error
// as "file:line:col: error: key 'x': expected ..." (exit 2).
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <string>

#include "drivers/driver_catalog.h"
#include "engine/core/error.h"
#include "engine/scene/scene.h"

namespace hapticd {

void add_check_command(CLI::App& app) {
  auto scene_path = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("check", "Validate a scene file and print a summary of it");
  cmd->add_option("SCENE", *scene_path, "scene file (YAML, format: hapticd-scene/1)")->required();
  cmd->callback([scene_path] {
    try {
      const scene::SceneSpec spec = scene::load_scene(*scene_path, {.drivers = &drivers::catalog()});
      std::cout << scene::summarize(spec);
    } catch (const scene::SceneError& e) {
      for (const auto& d : e.diagnostics()) std::cerr << d.str() << "\n";
      std::cerr << *scene_path << ": " << e.diagnostics().size() << (e.diagnostics().size() == 1 ? " error" : " errors")
                << "\n";
      throw CLI::RuntimeError(kExitBadInput);
    } catch (const InputError& e) {
      std::cerr << e.what() << "\n";
      throw CLI::RuntimeError(kExitBadInput);
    }
  });
}

}  // namespace hapticd
