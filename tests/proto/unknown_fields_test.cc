#include "proto/unknown_fields.h"

#include "google/protobuf/unknown_field_set.h"
#include "gtest/gtest.h"
#include "stitchlab/v1/job.pb.h"

namespace stitchlab {
namespace {

v1::JobSpec TrainSpec() {
  v1::JobSpec spec;
  v1::TrainSpec* train = spec.mutable_train();
  train->mutable_model()->set_architecture(v1::ARCHITECTURE_UNET);
  train->mutable_train()->set_steps(10);
  return spec;
}

TEST(UnknownFieldsTest, FieldsAndEnumValuesOfANewerBuildAreFoundWithTheirPath) {
  EXPECT_EQ(FirstUnknownField(TrainSpec()), std::nullopt);

  v1::JobSpec newer_field = TrainSpec();
  v1::ModelConfig* model = newer_field.mutable_train()->mutable_model();
  model->GetReflection()->MutableUnknownFields(model)->AddVarint(42, 1);
  EXPECT_EQ(FirstUnknownField(newer_field), "train.model: field 42");

  v1::JobSpec newer_value = TrainSpec();
  newer_value.mutable_train()->mutable_model()->set_architecture(static_cast<v1::Architecture>(77));
  EXPECT_EQ(FirstUnknownField(newer_value), "train.model.architecture: value 77");

  // Read back from bytes, as a worker receives a spec.
  v1::JobSpec parsed;
  ASSERT_TRUE(parsed.ParseFromString(newer_field.SerializeAsString()));
  EXPECT_EQ(FirstUnknownField(parsed), "train.model: field 42");
}

}  // namespace
}  // namespace stitchlab
