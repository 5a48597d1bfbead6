#pragma once
// Draws the images of a run folder offscreen (OSMesa) and writes them beside its files:
// trajectory.png, scene.png and timeline.png (outputs.md). `afrlio run` calls render_run at the
// end of a run unless --no-render; `afrlio render RUNDIR` calls it on an existing folder. The same
// folder always gives the same image bytes (on one machine: same Mesa, FreeType, font and zlib).
#include <filesystem>
#include <vector>

#include "tools/render/render_error.hpp"
#include "tools/render/render_options.hpp"
#include "tools/render/run_data.hpp"

namespace afrlio::tools {

struct RenderedImage {
  std::filesystem::path file;
  int width = 0, height = 0;
};

// Reads `rundir` (load_run) and writes the images selected in `options` into it, atomically.
// Throws RenderInputError for a missing or malformed file (one sentence naming it), FontError
// when no font is installed, std::runtime_error when OSMesa or a write fails.
std::vector<RenderedImage> render_run(const std::filesystem::path& rundir,
                                      const RenderOptions& options = {});

// The same from data already in memory, written into `out_dir`.
std::vector<RenderedImage> render_run(const RunData& run, const std::filesystem::path& out_dir,
                                      const RenderOptions& options = {});

}  // namespace afrlio::tools
