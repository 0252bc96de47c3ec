# A one-layer linear predictor: the smallest family, and the worked example of
# docs/architecture.md ("adding a model family"). Per agent, the 8 observed displacements (16
# numbers) -> Lin(16 -> 12 x 5) -> the head of every future step.
trajmicro_model_family(linear
  MODELS linear-displacement
  RUNTIME runtime                                 # features.hpp: the input rows of a scene
  HOST_SOURCES src/spec.cpp src/reference.cpp     # spec reader, float reference
  CODEGEN_SOURCES src/family.cpp                  # the op graph
  MODEL_TESTS tests/linear_test.cpp               # generated == reference == constant velocity
  TEST_MODELS toy_linear_cv_8 tests/constant_velocity.json 8)
