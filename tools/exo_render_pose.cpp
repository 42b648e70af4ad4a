// exo-render-pose: draw one pose of the model headless (OSMesa) to a PNG, to look at the model or a
// posture. Bad input: a message naming the option and value, exit 2.
//
//   exo-render-pose --pose hip_flexion_r=0.5,knee_angle_r=-0.6 --activation all=0.1,vasti_r=1 --out
//   pose.png exo-render-pose --model data/models/h0914v3.yaml --size 800x600 --supersample 2
//   --no-ground --out pose.png
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "core/cli.h"
#include "core/error.h"
#include "core/node.h"
#include "io/atomic_file.h"
#include "io/json.h"
#include "io/yaml.h"
#include "model/kinematics.h"
#include "model/model_spec.h"
#include "render/png.h"
#include "render/renderer.h"
#include "render/scene.h"

namespace {

using exo::InputError;

constexpr const char* kUsage =
    "exo-render-pose: one OSMesa frame of the model at a pose (PNG).\n"
    "usage: exo-render-pose [--model FILE.yaml] [--pose COORD=VALUE,...] [--activation A | "
    "NAME=A,...]\n"
    "                       [--size WxH] [--supersample N] [--no-ground] [--no-muscles] --out "
    "FILE.png\n"
    "  coordinates in rad (pelvis_tx/ty in m), defaults from the model (pelvis_ty = 1); activation "
    "names are\n"
    "  muscles, side-less groups (vasti) or all; colour blue (a = 0) to red (a = 1).\n";

int run(int argc, char** argv) {
  std::string model_path = std::string(EXO_SOURCE_DIR) + "/data/models/h0914v3.yaml";
  std::string pose_text, activation_text, out;
  exo::render::RenderOptions ro;
  ro.supersample = 2;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw InputError(a, "expected a value");
      return argv[++i];
    };
    if (a == "--model")
      model_path = value();
    else if (a == "--pose")
      pose_text = value();
    else if (a == "--activation")
      activation_text = value();
    else if (a == "--out")
      out = value();
    else if (a == "--supersample")
      ro.supersample = exo::cli::parse_int(a, value());
    else if (a == "--no-ground")
      ro.scene.ground = false;
    else if (a == "--no-muscles")
      ro.scene.muscles = false;
    else if (a == "--size") {
      const std::string s = value();
      const std::size_t x = s.find('x');
      if (x == std::string::npos) throw InputError(a, "expected WxH, got \"" + s + "\"");
      ro.width = exo::cli::parse_int(a, s.substr(0, x));
      ro.height = exo::cli::parse_int(a, s.substr(x + 1));
    } else if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else {
      throw InputError(a, std::string("unknown option\n") + kUsage);
    }
  }
  if (out.empty()) throw InputError("--out", std::string("expected an output PNG path\n") + kUsage);
  if (ro.width < 1 || ro.height < 1 || ro.width > 8192 || ro.height > 8192)
    throw InputError("--size", "expected 1..8192 px per side");
  if (ro.supersample < 1 || ro.supersample > 4) throw InputError("--supersample", "expected 1..4");

  const exo::model::ModelSpec spec =
      exo::model::make_model_spec(exo::io::load_yaml_file(model_path));
  std::vector<exo::model::NamedValue> values;
  if (!pose_text.empty()) {
    for (const auto& [name, v] : exo::cli::parse_assignments("--pose", pose_text)) {
      if (exo::model::find_coordinate_index(spec, name) < 0)
        throw InputError("--pose", "unknown coordinate \"" + name + "\"");
      values.push_back({name, v});
    }
  }
  exo::render::Pose pose;
  pose.q = exo::model::make_coordinates(spec, values);
  pose.activation.assign(spec.muscles.size(), 0.0);
  if (!activation_text.empty()) {
    for (const auto& [name, v] : exo::cli::parse_assignments("--activation", activation_text)) {
      bool matched = false;
      for (std::size_t m = 0; m < spec.muscles.size(); ++m) {
        if (exo::model::muscle_matches(name, spec.muscles[m]))
          pose.activation[m] = v, matched = true;
      }
      if (!matched) throw InputError("--activation", "\"" + name + "\" matches no muscle");
    }
  }
  const exo::model::Vec3 pelvis = exo::render::find_pelvis_origin(spec, pose.q);
  ro.camera = exo::render::make_side_camera({pelvis[0], 0.9, 0}, 1.4, 2.0,
                                            static_cast<double>(ro.width) / ro.height);
  ro.ground_centre_x = pelvis[0];
  exo::render::Renderer renderer;
  const exo::render::Image img = renderer.render(spec, pose, ro);
  exo::io::write_file_atomic(out, exo::render::encode_png(img));
  exo::Node summary = exo::Node::make_map({}, "");
  summary.set("out", exo::string_node(out));
  summary.set("width", exo::number_node(img.width));
  summary.set("height", exo::number_node(img.height));
  std::printf("%s\n", exo::io::to_json(summary, 2).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return exo::cli::run_main("exo-render-pose", [&] { return run(argc, argv); });
}
