#include <iostream>
#include <memory>
#include <string>

#include "tools/cli/commands.hpp"
#include "tools/render/font.hpp"
#include "tools/render/render_run.hpp"

namespace afrlio::tools {

void register_render(CLI::App& app, CommandResult& result) {
  struct Args {
    std::string rundir;
    int supersample = 2;
    bool quiet = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("render", "(Re)draw the images of a run folder offscreen: "
                                           "trajectory.png, scene.png, timeline.png");
  cmd->add_option("rundir", args->rundir, "Run folder written by `afrlio run`")->required();
  cmd->add_option("--supersample", args->supersample, "Anti-aliasing factor, 1 (off) to 4")
      ->check(CLI::Range(1, 4));
  cmd->add_flag("--quiet", args->quiet, "Do not list the images written");
  cmd->callback([args, &result] {
    try {
      RenderOptions options;
      options.supersample = args->supersample;
      for (const auto& image : render_run(args->rundir, options))
        if (!args->quiet)
          std::cout << "wrote " << image.file.string() << " (" << image.width << " x "
                    << image.height << ")\n";
      result.exit_code = kExitOk;
    } catch (const RenderInputError& e) {
      std::cerr << "afrlio render: " << e.what() << "\n";
      result.exit_code = kExitBadInput;
    } catch (const FontError& e) {
      std::cerr << "afrlio render: " << e.what() << "\n";
      result.exit_code = kExitFailure;
    } catch (const std::exception& e) {
      std::cerr << "afrlio render: " << e.what() << "\n";
      result.exit_code = kExitFailure;
    }
  });
}

}  // namespace afrlio::tools
