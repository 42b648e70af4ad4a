// The study's subjects: the config's model with a subject's scalings, the controller and gains of a .par file,
// gains written and read back exactly, and errors that name the key.
#include <gtest/gtest.h>

#include "core/error.h"
#include "io/yaml.h"
#include "study/subject.h"
#include "testing/scratch_dir.h"

namespace exo::study {
namespace {

const std::string kSource = EXO_SOURCE_DIR;

Node pipeline_root() { return io::load_yaml_file(kSource + "/pipeline.yaml"); }

double optimal_fiber_length(const model::ModelSpec& spec, const std::string& muscle) {
  for (const model::Muscle& m : spec.muscles)
    if (m.name == muscle) return m.optimal_fiber_length;
  ADD_FAILURE() << "no muscle " << muscle;
  return 0;
}

TEST(Subject, ThePatientsHamstringsHaveAFifthShorterOptimalFibreLength) {
  const Node root = pipeline_root();
  const model::ModelSpec healthy = load_subject_model(root, kSource, "healthy");
  const model::ModelSpec patient = load_subject_model(root, kSource, "patient");
  for (const char* m : {"hamstrings_r", "hamstrings_l"})
    EXPECT_NEAR(optimal_fiber_length(patient, m), 0.8 * optimal_fiber_length(healthy, m), 1e-12) << m;
  EXPECT_DOUBLE_EQ(optimal_fiber_length(patient, "vasti_r"), optimal_fiber_length(healthy, "vasti_r"));
}

TEST(Subject, LoadsModelControllerGainsAndInitialState) {
  const Node root = pipeline_root();
  const auto s = load_subject(root, kSource, "healthy", kSource + "/data/params/healthy_tuned.par");
  EXPECT_EQ(s->name, "healthy");
  EXPECT_EQ(s->model->num_muscles(), 14);
  EXPECT_EQ(s->gains.values.size(), s->controller.layout.size());
  EXPECT_EQ(s->init.name, controller_initial_state(root));
  /* without a gains file the gains stay empty (the tuner brings its start) */
  EXPECT_TRUE(load_subject(root, kSource, "patient", "")->gains.values.empty());
}

TEST(Subject, ErrorsNameTheKey) {
  const Node root = pipeline_root();
  try {
    load_subject_model(root, kSource, "nobody");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("subjects.nobody"), std::string::npos) << e.what();
  }
  const model::ModelSpec spec = load_model(root, kSource);
  EXPECT_THROW(find_init(spec, "NoSuchState", "controller.initial_state"), InputError);
  EXPECT_EQ(config_path("/a/b", "/abs/x.par"), "/abs/x.par");
  EXPECT_EQ(config_path("/a/b", "data/x.par"), "/a/b/data/x.par");
}

TEST(Subject, GainsRoundTripExactly) {
  testing::ScratchDir scratch;
  const Node root = pipeline_root();
  const auto s = load_subject(root, kSource, "patient", kSource + "/data/params/patient_tuned.par");
  const std::string path = scratch.file("gains.par");
  save_gains(s->controller.layout, s->gains, path);
  const control::ReflexGains back = load_gains(s->controller.layout, path);
  ASSERT_EQ(back.values.size(), s->gains.values.size());
  for (std::size_t i = 0; i < back.values.size(); ++i) EXPECT_EQ(back.values[i], s->gains.values[i]) << i;
}

}  // namespace
}  // namespace exo::study
