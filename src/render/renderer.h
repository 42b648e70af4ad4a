// Offscreen rendering of model poses with OSMesa (Mesa's llvmpipe software rasteriser, legacy GL
// with fixed-function lighting; toolchain.md §3). Headless: needs no X server or DISPLAY.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "model/model_spec.h"
#include "render/image.h"
#include "render/scene.h"

namespace exo::render {

/// Frame options: size, camera, contents.
struct RenderOptions {
  int width = 800;   ///< [px]
  int height = 600;  ///< [px]
  int supersample =
      1;          ///< render at this factor x the size and box-filter down (anti-aliasing), 1..4.
  Camera camera;  ///< see make_side_camera.
  SceneOptions scene;       ///< what is drawn.
  Rgb background{1, 1, 1};  ///< clear colour (white).
  double ground_centre_x =
      0;  ///< ground centred here [m] (the camera target's x in a following view).
};

/// An OSMesa context (RGBA, 24-bit depth) and its colour buffer. Creating one costs ~35-120 ms, so
/// make one per process and reuse it for every frame. Not thread-safe: use it from one thread at a
/// time.
class Renderer {
 public:
  /// Creates the context; aborts (EXO_DEMAND) when OSMesa cannot create one.
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Draws an already built mesh.
  Image render_mesh(const Mesh& mesh, const RenderOptions& options);
  /// Draws one pose of the model (make_pose_mesh + render_mesh).
  Image render(const model::ModelSpec& spec, const Pose& pose, const RenderOptions& options);

  /// GL_RENDERER and GL_VERSION of the context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits) / 4.5
  /// (Compatibility Profile) Mesa 22.3.6".
  std::string describe();

 private:
  void make_current(int width, int height);
  void* context_ = nullptr;  ///< OSMesaContext
  std::vector<std::uint8_t> buffer_;
  int width_ = 0, height_ = 0;
};

}  // namespace exo::render
