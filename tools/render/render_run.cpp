#include "tools/render/render_run.hpp"

#include "tools/render/png_io.hpp"
#include "tools/render/scene_image.hpp"
#include "tools/render/timeline_image.hpp"
#include "tools/render/trajectory_image.hpp"

namespace afrlio::tools {

std::vector<RenderedImage> render_run(const RunData& run, const std::filesystem::path& out_dir,
                                      const RenderOptions& options) {
  if (options.supersample < 1 || options.supersample > 4)
    throw std::invalid_argument("supersampling " + std::to_string(options.supersample) +
                                " is out of range (1 to 4)");
  if (run.estimate.size() != run.estimate_modes.size())
    throw std::invalid_argument("run data has " + std::to_string(run.estimate.size()) +
                                " estimate poses but " + std::to_string(run.estimate_modes.size()) +
                                " modes");
  std::vector<RenderedImage> written;
  if (!options.draw_trajectory && !options.draw_scene && !options.draw_timeline) return written;
  Renderer renderer;
  const auto save = [&](const char* name, const Image& image) {
    const std::filesystem::path file = out_dir / name;
    write_png(file, image);
    written.push_back({file, image.width, image.height});
  };
  if (options.draw_trajectory) save("trajectory.png", draw_trajectory_image(renderer, run, options));
  if (options.draw_scene) save("scene.png", draw_scene_image(renderer, run, options));
  if (options.draw_timeline) save("timeline.png", draw_timeline_image(renderer, run, options));
  return written;
}

std::vector<RenderedImage> render_run(const std::filesystem::path& rundir,
                                      const RenderOptions& options) {
  return render_run(load_run(rundir), rundir, options);
}

}  // namespace afrlio::tools
