// Loading BT.CPP v4 XML: subtrees and blackboard scoping, ports, model export, and the errors
// that name the file, line and node.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "brigade/testing/testing.hpp"
#include "bt_test_nodes.hpp"

namespace brigade::bt {
namespace {
using testing::registerTestLeaves;
using testing::errorOf;
using testing::wrap;


TEST(XmlLoader, SubTreeRemappingAutoremapAndRootKeys) {
  BehaviorTreeFactory f;
  auto tree = f.createTreeFromText(R"(
<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence>
      <Script code="target := 7; shared := 1; @global := 'root'"/>
      <SubTree ID="Remapped" goal="{target}" result="{out}" fixed="2.5"/>
      <SubTree ID="Auto" _autoremap="true"/>
      <SubTree ID="Isolated"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Remapped">
    <Script code="result := goal * fixed"/>
  </BehaviorTree>
  <BehaviorTree ID="Auto">
    <Script code="shared += 1; _private := 5"/>
  </BehaviorTree>
  <BehaviorTree ID="Isolated">
    <Script code="shared := 100; @global := @global .. '!'"/>
  </BehaviorTree>
</root>)");
  EXPECT_EQ(tree.tickOnce(), NodeStatus::Success);
  auto bb = tree.rootBlackboard();
  EXPECT_DOUBLE_EQ(*bb->get<double>("out"), 17.5);
  EXPECT_EQ(bb->get<int>("shared"), 2);  // the isolated subtree's `shared` is its own
  EXPECT_FALSE(bb->getEntry("_private"));  // keys starting with '_' are not autoremapped
  EXPECT_EQ(bb->get<std::string>("global"), "root!");
  ASSERT_EQ(tree.subtrees().size(), 4u);
  EXPECT_EQ(tree.subtrees()[1].instance_name, "Remapped::3");
  for (std::size_t i = 0; i < tree.nodes().size(); ++i) EXPECT_EQ(tree.nodes()[i]->uid(), i + 1);
}

TEST(XmlLoader, CasesFromBtCppsSubtreeTests) {
  BehaviorTreeFactory f;
  f.registerBehaviorTreeFromText(R"(<root BTCPP_format="4">
    <BehaviorTree ID="MainTree"><Sequence><Script code="value:=0"/><SubTree ID="mySubtree" value="{value}"/></Sequence></BehaviorTree>
    <BehaviorTree ID="mySubtree"><Script code="value:=1"/></BehaviorTree></root>)");
  Tree t = f.createTree("MainTree");
  t.tickOnce();
  EXPECT_EQ(t.subtrees()[1].blackboard->get<int>("value"), 1);
  EXPECT_EQ(t.subtrees()[0].blackboard->get<int>("value"), 1);

  Tree literals = f.createTreeFromText(R"(<root BTCPP_format="4" main_tree_to_execute="MainTree">
    <BehaviorTree ID="MainTree"><Sequence><SubTree ID="DoMath" int_val="42" dbl_val="3.14" str_val="hello" remapped_val="{from_parent}"/></Sequence></BehaviorTree>
    <BehaviorTree ID="DoMath"><Sequence><ScriptCondition code=" int_val + 1 == 43 "/><ScriptCondition code=" dbl_val > 3.0 "/>
      <ScriptCondition code=" remapped_val + 1 == 101 "/><ScriptCondition code=" str_val == 'hello' "/></Sequence></BehaviorTree></root>)");
  literals.rootBlackboard()->set("from_parent", 100);
  EXPECT_EQ(literals.tickWhileRunning({}), NodeStatus::Success);
}

TEST(XmlLoader, PortsAreCheckedWhenTheTreeIsCreated) {
  BehaviorTreeFactory f;
  EXPECT_NE(errorOf([&] { f.createTreeFromText(wrap(R"(<Repeat num_cycles="three"><AlwaysSuccess/></Repeat>)")); }).find("can not be converted to int"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { f.createTreeFromText(wrap(R"(<Repeat cycles="3"><AlwaysSuccess/></Repeat>)")); }).find("a port with name [cycles]"), std::string::npos);
  const std::string missing = errorOf([&] { f.createTreeFromText(wrap("\n<Repeat>\n<AlwaysSuccess/></Repeat>")); });
  EXPECT_NE(missing.find("<text>:2: <Repeat>: missing required input port [num_cycles]"), std::string::npos) << missing;
  // The same key used with two types.
  f.registerSimpleAction("NeedsInt", [](TreeNode&) { return NodeStatus::Success; }, {InputPort<int>("v")});
  f.registerSimpleAction("NeedsPose", [](TreeNode&) { return NodeStatus::Success; }, {InputPort<Eigen::Vector3d>("v")});
  EXPECT_NE(errorOf([&] { f.createTreeFromText(wrap(R"(<Sequence><NeedsInt v="{k}"/><NeedsPose v="{k}"/></Sequence>)")); }).find("was created with type [int]"),
            std::string::npos);
  const std::string script = errorOf([&] { f.createTreeFromText(wrap(R"(<Script code="x := := 1"/>)")); });
  EXPECT_NE(script.find("Expected operand"), std::string::npos) << script;
  EXPECT_NE(errorOf([&] { f.createTreeFromText(wrap(R"(<AlwaysSuccess _skipIf="1 +"/>)")); }).find("bad script in _skipIf"), std::string::npos);
}

TEST(XmlLoader, InputsConvertAndOutputsWrite) {
  BehaviorTreeFactory f;
  f.registerSimpleAction(
      "Offset",
      [](TreeNode& n) {
        const Eigen::Vector3d p = n.getInput<Eigen::Vector3d>("point").value();
        const double up = n.getInput<double>("up").value();
        n.setOutput("result", Eigen::Vector3d(p + Eigen::Vector3d(0, 0, up))).value();
        return NodeStatus::Success;
      },
      {InputPort<Eigen::Vector3d>("point"), InputPort<double>("up", "3.0", "metres"), OutputPort<Eigen::Vector3d>("result")});
  auto tree = f.createTreeFromText(wrap(R"(<Sequence><Offset point="1;2;3" result="{attack}"/><Offset point="{attack}" up="0.5" result="{again}"/></Sequence>)"));
  EXPECT_EQ(tree.tickOnce(), NodeStatus::Success);
  EXPECT_TRUE(tree.rootBlackboard()->get<Eigen::Vector3d>("again")->isApprox(Eigen::Vector3d(1, 2, 6.5)));
  EXPECT_NE(errorOf([&] { f.createTreeFromText(wrap(R"(<Offset point="1;2" result="{r}"/>)")); }).find("not a position"), std::string::npos);
}

TEST(XmlLoader, StructuralErrorsNameTheLineAndNode) {
  BehaviorTreeFactory f;
  auto line = [&](const std::string& xml) { return errorOf([&] { f.createTreeFromText(xml); }); };
  EXPECT_NE(line("<root BTCPP_format=\"4\">\n<BehaviorTree ID=\"M\">\n<Sequence>\n<Unknown/>\n</Sequence></BehaviorTree></root>").find("<text>:4: Node not recognized: Unknown"),
            std::string::npos);
  EXPECT_NE(line(wrap("<Inverter><AlwaysSuccess/><AlwaysSuccess/></Inverter>")).find("must have exactly 1 child"), std::string::npos);
  EXPECT_NE(line(wrap("<AlwaysSuccess><AlwaysSuccess/></AlwaysSuccess>")).find("must not have any child"), std::string::npos);
  EXPECT_NE(line(wrap("<Sequence/>")).find("must have 1 or more children"), std::string::npos);
  EXPECT_NE(line(wrap("<TryCatch><AlwaysSuccess/></TryCatch>")).find("at least 2 children"), std::string::npos);
  EXPECT_NE(line("<root main_tree_to_execute=\"A\"><BehaviorTree ID=\"A\"><SubTree ID=\"B\"/></BehaviorTree><BehaviorTree ID=\"B\"><SubTree ID=\"A\"/></BehaviorTree></root>")
                .find("Recursive behavior tree cycle detected"),
            std::string::npos);
  EXPECT_NE(line("<root BTCPP_format=\"4\"><BehaviorTree ID=\"A\"><SubTree ID=\"Missing\"/></BehaviorTree></root>").find("Can't find a tree with name: Missing"),
            std::string::npos);
  EXPECT_NE(line("<root><BehaviorTree ID=\"A\"><Sequence>").find("Error parsing the XML"), std::string::npos);
  EXPECT_NE(line("<tree/>").find("must have a root node called <root>"), std::string::npos);
  EXPECT_NE(line(wrap("<Action ID=\"Nope\"/>")).find("Node not recognized: Nope"), std::string::npos);
  EXPECT_NE(line(wrap("<Condition ID=\"Sequence\"><AlwaysSuccess/></Condition>")).find("is registered as a Control, not a Condition"), std::string::npos);
  EXPECT_NE(line("<root><BehaviorTree ID=\"A\"><AlwaysSuccess/></BehaviorTree><BehaviorTree ID=\"B\"><AlwaysSuccess/></BehaviorTree></root>")
                .find("main_tree_to_execute"),
            std::string::npos);
}

TEST(XmlLoader, SubTreeModelPortsAreMandatoryUnlessDefaulted) {
  BehaviorTreeFactory f;
  const std::string xml = R"(<root BTCPP_format="4" main_tree_to_execute="Main">
    <BehaviorTree ID="Main"><SubTree ID="Sub" REMAP/></BehaviorTree>
    <BehaviorTree ID="Sub"><Script code="y := x + gain"/></BehaviorTree>
    <TreeNodesModel><SubTree ID="Sub"><input_port name="x"/><input_port name="gain" default="2"/></SubTree></TreeNodesModel></root>)";
  auto with = [&](const std::string& remap) {
    std::string s = xml;
    s.replace(s.find("REMAP"), 5, remap);
    return s;
  };
  EXPECT_NE(errorOf([&] { f.createTreeFromText(with("")); }).find("mandatory port called [x]"), std::string::npos);
  auto tree = f.createTreeFromText(with(R"(x="1")"));
  EXPECT_EQ(tree.tickOnce(), NodeStatus::Success);
  EXPECT_DOUBLE_EQ(tree.subtrees()[1].blackboard->get<double>("y").value(), 3.0);
}

TEST(XmlLoader, ModelExportRoundTripsThroughStubs) {
  BehaviorTreeFactory f;
  f.registerSimpleAction("GoTo", [](TreeNode&) { return NodeStatus::Success; },
                         {InputPort<Eigen::Vector3d>("goal", "the waypoint"), InputPort<double>("speed", "1.5", "m/s"), OutputPort<std::string>("error")});
  const std::string model = f.exportModel();
  EXPECT_NE(model.find(R"(<Action ID="GoTo">)"), std::string::npos);
  EXPECT_NE(model.find(R"(<input_port name="speed" type="double" default="1.5">m/s</input_port>)"), std::string::npos) << model;
  EXPECT_EQ(model.find("Sequence"), std::string::npos);  // built-ins only on request
  BehaviorTreeFactory g;
  EXPECT_EQ(g.registerStubsFromModel(model), 1u);
  EXPECT_NE(errorOf([&] { g.createTreeFromText(wrap(R"(<GoTo goal="1;2;3" speed="fast"/>)")); }).find("can not be converted to double"), std::string::npos);
  EXPECT_EQ(g.createTreeFromText(wrap(R"(<GoTo goal="1;2;3" error="{e}"/>)")).tickOnce(), NodeStatus::Success);
}

TEST(XmlLoader, TreeXmlCarriesTheUids) {
  BehaviorTreeFactory f;
  auto tree = f.createTreeFromText(R"(<root BTCPP_format="4" main_tree_to_execute="Main">
    <BehaviorTree ID="Main"><Sequence name="top"><SubTree ID="Sub" v="{w}"/><AlwaysSuccess _skipIf="false"/></Sequence></BehaviorTree>
    <BehaviorTree ID="Sub"><Repeat num_cycles="2"><AlwaysSuccess/></Repeat></BehaviorTree></root>)");
  const std::string xml = tree.toXml();
  EXPECT_NE(xml.find(R"(<Sequence name="top" _uid="1">)"), std::string::npos) << xml;
  // uids in creation order: a SubTree's nodes come right after it, as BT.CPP numbers them
  EXPECT_NE(xml.find(R"(<SubTree ID="Sub" _fullpath="Sub::2" _uid="2" v="{w}"/>)"), std::string::npos) << xml;
  EXPECT_NE(xml.find(R"(<AlwaysSuccess name="AlwaysSuccess" _uid="5" _skipIf="false"/>)"), std::string::npos) << xml;
  EXPECT_NE(xml.find(R"(<BehaviorTree ID="Sub" _fullpath="Sub::2">)"), std::string::npos) << xml;
  EXPECT_NE(xml.find(R"(<Repeat name="Repeat" _uid="3" num_cycles="2">)"), std::string::npos) << xml;
}

TEST(XmlLoader, IncludesResolveRelativeToTheIncludingFile) {
  const auto dir = std::filesystem::temp_directory_path() / "brigade_bt_include_test";
  std::filesystem::create_directories(dir / "sub");
  std::ofstream(dir / "main.xml") << R"(<root BTCPP_format="4" main_tree_to_execute="Main"><include path="sub/a.xml"/>
    <BehaviorTree ID="Main"><SubTree ID="A"/></BehaviorTree></root>)";
  std::ofstream(dir / "sub" / "a.xml") << R"(<root BTCPP_format="4"><include path="b.xml"/><BehaviorTree ID="A"><SubTree ID="B"/></BehaviorTree></root>)";
  std::ofstream(dir / "sub" / "b.xml") << R"(<root BTCPP_format="4"><BehaviorTree ID="B"><AlwaysSuccess/></BehaviorTree></root>)";
  std::ofstream(dir / "loop.xml") << R"(<root BTCPP_format="4"><include path="loop.xml"/><BehaviorTree ID="L"><AlwaysSuccess/></BehaviorTree></root>)";
  std::ofstream(dir / "missing.xml") << "<root BTCPP_format=\"4\">\n<include path=\"nowhere.xml\"/><BehaviorTree ID=\"L\"><AlwaysSuccess/></BehaviorTree></root>";
  BehaviorTreeFactory f;
  EXPECT_EQ(f.createTreeFromFile(dir / "main.xml").tickOnce(), NodeStatus::Success);
  EXPECT_NE(errorOf([&] { f.createTreeFromFile(dir / "loop.xml"); }).find("include cycle"), std::string::npos);
  const std::string missing = errorOf([&] { f.createTreeFromFile(dir / "missing.xml"); });
  EXPECT_NE(missing.find("missing.xml:2: <include path=\"nowhere.xml\">: cannot open"), std::string::npos) << missing;
  std::filesystem::remove_all(dir);
}

// ---- conformance with the trees of other projects -------------------------------------------

TEST(Conformance, Nav2NavigatorTreesLoadWithTheirModelStubbed) {
  BRIGADE_REQUIRE_DATA("bt/nav2/nav2_tree_nodes.xml");
  const auto dir = brigade::testing::sharedData("bt/nav2");
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const auto name = entry.path().filename().string();
    if (entry.path().extension() != ".xml" || name == "nav2_tree_nodes.xml" || name == "docking_application_example.xml") continue;
    BehaviorTreeFactory f;
    f.registerStubsFromModelFile(dir / "nav2_tree_nodes.xml");
    EXPECT_NO_THROW(f.createTreeFromFile(entry.path())) << name;
    EXPECT_TRUE(f.warnings().empty()) << name;
    ++loaded;
  }
  EXPECT_EQ(loaded, 15);
}

TEST(Conformance, DockingExampleIsRejectedAsBtCppRejectsIt) {
  BRIGADE_REQUIRE_DATA("bt/nav2/docking_application_example.xml");
  const auto dir = brigade::testing::sharedData("bt/nav2");
  BehaviorTreeFactory f;
  f.registerStubsFromModelFile(dir / "nav2_tree_nodes.xml");
  const std::string e = errorOf([&] { f.createTreeFromFile(dir / "docking_application_example.xml"); });
  EXPECT_NE(e.find("docking_application_example.xml:22: Node not recognized: inverter"), std::string::npos) << e;
  ASSERT_EQ(f.warnings().size(), 1u);
  EXPECT_NE(f.warnings()[0].find("BTCPP_format"), std::string::npos);
}

TEST(Conformance, BtCppIncludeTreesResolveAndSucceed) {
  BRIGADE_REQUIRE_DATA("bt/btcpp/tests/trees/parent_no_include.xml");
  const auto dir = brigade::testing::sharedData("bt/btcpp/tests/trees");
  for (const char* name : {"parent_no_include.xml", "parent_include_child.xml", "parent_include_child_include_child.xml",
                           "parent_include_child_include_parent.xml", "parent_include_child_include_sibling.xml"}) {
    BehaviorTreeFactory f;
    Tree t = f.createTreeFromFile(dir / name);
    EXPECT_EQ(t.tickWhileRunning({}), NodeStatus::Success) << name;
  }
}

TEST(Conformance, FuzzingCorpusLoadsOrFailsCleanly) {
  BRIGADE_REQUIRE_DATA("bt/btcpp/fuzzing/corpus/bt_corpus/corpus1.xml");
  for (const auto& entry : std::filesystem::directory_iterator(brigade::testing::sharedData("bt/btcpp/fuzzing/corpus/bt_corpus"))) {
    BehaviorTreeFactory f;
    try {
      Tree t = f.createTreeFromFile(entry.path());
      for (int i = 0; i < 5 && t.tickOnce() == NodeStatus::Running; ++i) {
      }
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(entry.path().filename().string()), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace brigade::bt
