// Ticking and creating trees, against BT.CPP 4.10 measured on this machine (issue 5): a 201-node
// tree (a Sequence of 20 Fallbacks of 8 AlwaysFailure + 1 AlwaysSuccess, every node visited each
// tick) ticks in about 33 us there, the same shape of `x := x + 1` Scripts in about 80 us; it is
// created from XML in about 230 us; Nav2's largest navigator tree (stubbed) loads in about 185 us.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "brigade/bt/factory.hpp"

namespace {

using namespace brigade::bt;

std::string fallbackTree() {
  std::string xml = R"(<root BTCPP_format="4"><BehaviorTree ID="Main"><Sequence>)";
  for (int i = 0; i < 20; ++i) {
    xml += "<Fallback>";
    for (int k = 0; k < 8; ++k) xml += "<AlwaysFailure/>";
    xml += "<AlwaysSuccess/></Fallback>";
  }
  return xml + "</Sequence></BehaviorTree></root>";
}

std::string scriptTree() {
  // Script always succeeds, so the inner nodes are Sequences: still 201 nodes, all ticked.
  std::string xml = R"(<root BTCPP_format="4"><BehaviorTree ID="Main"><Sequence>)";
  for (int i = 0; i < 20; ++i) {
    xml += "<Sequence>";
    for (int k = 0; k < 9; ++k) xml += R"(<Script code="x := x + 1"/>)";
    xml += "</Sequence>";
  }
  return xml + "</Sequence></BehaviorTree></root>";
}

void BM_TickFallbackTree(benchmark::State& state) {
  BehaviorTreeFactory f;
  Tree tree = f.createTreeFromText(fallbackTree());
  if (tree.nodes().size() != 201) state.SkipWithError("tree is not 201 nodes");
  for (auto _ : state) benchmark::DoNotOptimize(tree.tickOnce());
  state.counters["nodes"] = static_cast<double>(tree.nodes().size());
}
BENCHMARK(BM_TickFallbackTree)->Unit(benchmark::kMicrosecond);

void BM_TickScriptTree(benchmark::State& state) {
  BehaviorTreeFactory f;
  auto bb = Blackboard::create();
  bb->set("x", Value(std::int64_t{0}));
  Tree tree = f.createTreeFromText(scriptTree(), bb);
  for (auto _ : state) benchmark::DoNotOptimize(tree.tickOnce());
  state.counters["x"] = static_cast<double>(*bb->get<long>("x"));
}
BENCHMARK(BM_TickScriptTree)->Unit(benchmark::kMicrosecond);

void BM_CreateFallbackTree(benchmark::State& state) {
  BehaviorTreeFactory f;
  const std::string xml = fallbackTree();
  for (auto _ : state) {
    Tree tree = f.createTreeFromText(xml);
    benchmark::DoNotOptimize(tree.rootNode());
  }
}
BENCHMARK(BM_CreateFallbackTree)->Unit(benchmark::kMicrosecond);

void BM_LoadNav2LargestTree(benchmark::State& state) {
  const std::filesystem::path dir = std::filesystem::path(BRIGADE_SHARED_DATA) / "bt/nav2";
  if (!std::filesystem::exists(dir / "navigate_on_route_graph_w_recovery.xml")) {
    state.SkipWithError("../shared/data/bt/nav2 is absent");
    return;
  }
  BehaviorTreeFactory f;
  f.registerStubsFromModelFile(dir / "nav2_tree_nodes.xml");
  std::ifstream in(dir / "navigate_on_route_graph_w_recovery.xml");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string xml = ss.str();
  std::size_t nodes = 0;
  for (auto _ : state) {
    Tree tree = f.createTreeFromText(xml);
    nodes = tree.nodes().size();
  }
  state.counters["nodes"] = static_cast<double>(nodes);
}
BENCHMARK(BM_LoadNav2LargestTree)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
