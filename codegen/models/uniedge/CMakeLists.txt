# UniEdge (docs/models.md "UniEdge"): the patch graph, GATv2, the fusion GCN and the per-agent
# transformer, goal-conditioned (the forward reads ForwardConditions).
trajmicro_model_family(uniedge
  MODELS uniedge
  CONDITIONED                                     # the forward reads each agent's goal
  RUNTIME runtime                                 # nodes.hpp: motion, node features, input builders
  HOST_SOURCES src/spec.cpp src/reference.cpp src/experts.cpp  # spec, float reference, expert set
  CODEGEN_SOURCES src/family.cpp                  # the op graph
  TESTS tests/reference_test.cpp tests/experts_test.cpp  # float reference vs PyTorch goldens, expert set
  MODEL_TESTS tests/generated_test.cpp            # generated == float reference, bit for bit
  # The authors' ETH checkpoint at the three capacities of issue 16 (skipped where ../shared lacks it).
  TEST_MODELS uniedge_official_16 ../../specs/uniedge_eth_official.json 16
              uniedge_official_32 ../../specs/uniedge_eth_official.json 32
              uniedge_official_64 ../../specs/uniedge_eth_official.json 64)
