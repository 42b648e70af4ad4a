#define GL_GLEXT_PROTOTYPES 1
#include "render/renderer.h"

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <algorithm>

#include "core/error.h"

namespace exo::render {
namespace {

OSMesaContext ctx(void* p) { return static_cast<OSMesaContext>(p); }

}  // namespace

Renderer::Renderer() {
  context_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  EXO_DEMAND(context_ != nullptr, "OSMesaCreateContextExt failed");
}

Renderer::~Renderer() {
  if (context_ != nullptr) OSMesaDestroyContext(ctx(context_));
}

void Renderer::make_current(int width, int height) {
  EXO_DEMAND(width > 0 && height > 0 && width <= 16384 && height <= 16384,
             "frame size 1..16384 px");
  if (width != width_ || height != height_) {
    buffer_.assign(4 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0);
    width_ = width;
    height_ = height;
  }
  /* Re-binding every frame keeps several Renderer objects in one thread independent. */
  const GLboolean ok =
      OSMesaMakeCurrent(ctx(context_), buffer_.data(), GL_UNSIGNED_BYTE, width, height);
  EXO_DEMAND(ok == GL_TRUE, "OSMesaMakeCurrent failed");
}

std::string Renderer::describe() {
  make_current(std::max(width_, 1), std::max(height_, 1));
  auto str = [](GLenum e) {
    const GLubyte* s = glGetString(e);
    return s != nullptr ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return str(GL_RENDERER) + " / " + str(GL_VERSION);
}

Image Renderer::render_mesh(const Mesh& mesh, const RenderOptions& o) {
  EXO_DEMAND(o.supersample >= 1 && o.supersample <= 4, "supersample 1..4");
  const int w = o.width * o.supersample, h = o.height * o.supersample;
  make_current(w, h);

  glViewport(0, 0, w, h);
  glClearColor(o.background.r, o.background.g, o.background.b, 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glShadeModel(GL_SMOOTH);

  const Mat4 proj = make_projection_matrix(o.camera, static_cast<double>(o.width) / o.height);
  const Mat4 view = make_view_matrix(o.camera);
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(proj.data());
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(view.data());

  /* One directional light from above, in front and on the camera's side (w = 0: a direction in
     ground, transformed by the view matrix loaded above). */
  const GLfloat light_dir[4] = {0.35f, 0.8f, 0.6f, 0.0f};
  const GLfloat ambient[4] = {0.38f, 0.38f, 0.38f, 1.0f};
  const GLfloat diffuse[4] = {0.68f, 0.68f, 0.68f, 1.0f};
  const GLfloat black[4] = {0, 0, 0, 1};
  const GLfloat no_global_ambient[4] = {0, 0, 0, 1};
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, no_global_ambient);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_FALSE);
  glLightfv(GL_LIGHT0, GL_POSITION, light_dir);
  glLightfv(GL_LIGHT0, GL_AMBIENT, ambient);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  glLightfv(GL_LIGHT0, GL_SPECULAR, black);
  glEnable(GL_LIGHT0);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glEnable(GL_NORMALIZE);

  if (!mesh.positions.empty()) {
    glEnable(GL_LIGHTING);
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_NORMAL_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
    glVertexPointer(3, GL_FLOAT, 0, mesh.positions.data());
    glNormalPointer(GL_FLOAT, 0, mesh.normals.data());
    glColorPointer(3, GL_FLOAT, 0, mesh.colours.data());
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(mesh.positions.size() / 3));
    glDisableClientState(GL_NORMAL_ARRAY);
  }
  if (!mesh.line_positions.empty()) {
    glDisable(GL_LIGHTING);
    glLineWidth(static_cast<GLfloat>(std::max(1, h / 400)));
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
    glVertexPointer(3, GL_FLOAT, 0, mesh.line_positions.data());
    glColorPointer(3, GL_FLOAT, 0, mesh.line_colours.data());
    glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(mesh.line_positions.size() / 3));
  }
  glDisableClientState(GL_VERTEX_ARRAY);
  glDisableClientState(GL_COLOR_ARRAY);
  glFinish();
  EXO_DEMAND(glGetError() == GL_NO_ERROR, "OpenGL error while drawing");

  /* OSMesa's buffer has row 0 at the bottom (OSMESA_Y_UP = 1): flip into a top-down image. */
  GLint y_up = 1;
  OSMesaGetIntegerv(OSMESA_Y_UP, &y_up);
  Image img;
  img.width = w;
  img.height = h;
  img.rgba.resize(buffer_.size());
  const std::size_t row = 4 * static_cast<std::size_t>(w);
  for (int y = 0; y < h; ++y) {
    const int src = y_up ? h - 1 - y : y;
    std::copy_n(buffer_.data() + row * static_cast<std::size_t>(src), row,
                img.rgba.data() + row * static_cast<std::size_t>(y));
  }
  return downsample(img, o.supersample);
}

Image Renderer::render(const model::ModelSpec& spec, const Pose& pose,
                       const RenderOptions& options) {
  return render_mesh(make_pose_mesh(spec, pose, options.scene, options.ground_centre_x), options);
}

}  // namespace exo::render
