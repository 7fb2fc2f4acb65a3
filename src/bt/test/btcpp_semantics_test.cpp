// Issue 14: five cases where BT.CPP 4.10's own tests and this engine disagreed, each written
// from BT.CPP's documented semantics (gtest_reactive, gtest_subtree, gtest_factory,
// gtest_port_type_rules, gtest_name_validation): async children of a ReactiveSequence and
// ticks that never return, SubTree literals beside _autoremap, createTreeFromText seeing the
// trees registered before, the blackboard's type lock, and the names BT.CPP refuses; then the
// review's follow-ups: unnamed trees across documents, the re-tick limit's message and a
// 200,000-cycle Repeat, a number into a string entry, an async child under a wrapper.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "bt_test_nodes.hpp"

namespace brigade::bt {
namespace {
using testing::registerTestLeaves;
using testing::errorOf;
using testing::wrap;


bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// "Say": an action that appends its `message` input to a list (BT.CPP's PrintToConsole).
std::shared_ptr<std::vector<std::string>> registerSay(BehaviorTreeFactory& f) {
  auto said = std::make_shared<std::vector<std::string>>();
  f.registerSimpleAction(
      "Say",
      [said](TreeNode& self) {
        auto m = self.getInput<std::string>("message");
        if (!m) return NodeStatus::Failure;
        said->push_back(*m);
        return NodeStatus::Success;
      },
      {InputPort<std::string>("message")});
  return said;
}

// ---- 1. a ReactiveSequence with two asynchronous children; ticks that never return ----------

TEST(BtCppSemantics, ReactiveSequenceWithTwoAsyncSequencesIsRefusedAtCreation) {
  // gtest_reactive's TwoAsyncNodesInReactiveSequence: BT.CPP throws when the tree is created.
  BehaviorTreeFactory f;
  registerTestLeaves(f);
  const std::string xml = R"(<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <ReactiveSequence>
      <AsyncSequence name="first"><Leaf id="a"/><Leaf id="b"/><Leaf id="c"/></AsyncSequence>
      <Control ID="AsyncSequence" name="second"><Leaf id="d"/><Leaf id="e"/><Leaf id="f"/></Control>
    </ReactiveSequence>
  </BehaviorTree>
</root>)";
  const std::string e = errorOf([&] { f.createTreeFromText(xml); });
  EXPECT_TRUE(contains(e, "<text>:3: A ReactiveSequence cannot have more than one async child (AsyncSequence at lines 4 and 5)")) << e;
  // One async child is what ReactiveSequence is for.
  Tree ok = f.createTreeFromText(wrap(R"(<ReactiveSequence><Cond id="ok"/><AsyncSequence><Leaf id="a"/><Leaf id="b"/></AsyncSequence></ReactiveSequence>)"));
  EXPECT_EQ(ok.tickWhileRunning({}), NodeStatus::Success);
}

TEST(BtCppSemantics, ALivelockedTreeFailsItsTickInsteadOfSpinning) {
  // BT.CPP does not refuse this one (its check is for ReactiveSequence only) and its tickOnce()
  // never returns: each AsyncFallback yields after a failing child, and the reactive parent then
  // halts the other, so the two restart each other forever with a wake-up pending.
  BehaviorTreeFactory f;
  auto s = registerTestLeaves(f);
  (*s)["a1"].result = (*s)["a2"].result = (*s)["b1"].result = (*s)["b2"].result = NodeStatus::Failure;
  Tree t = f.createTreeFromText(wrap(R"(<ReactiveFallback>
      <AsyncFallback name="first"><Cond id="a1"/><Cond id="a2"/></AsyncFallback>
      <AsyncFallback name="second"><Cond id="b1"/><Cond id="b2"/></AsyncFallback>
    </ReactiveFallback>)"));
  const std::string e = errorOf([&] { t.tickOnce(); });
  EXPECT_TRUE(contains(e, "re-tick limit Tree::kMaxWakeUpTicks")) << e;
  EXPECT_TRUE(contains(e, "AsyncFallback")) << e;  // names the nodes that were running
  EXPECT_EQ(t.rootNode()->status(), NodeStatus::Idle);  // and halted the tree
  for (const auto& n : t.nodes()) EXPECT_EQ(n->status(), NodeStatus::Idle) << n->fullPath();
  // The bound counts re-ticks, not work done: about one re-tick per child completed at once.
  EXPECT_LE((*s)["a1"].ticks, static_cast<int>(Tree::kMaxWakeUpTicks));
  EXPECT_GE((*s)["a1"].ticks, static_cast<int>(Tree::kMaxWakeUpTicks) / 4);
}

TEST(BtCppSemantics, LongLegitimateWakeUpChainsStillCompleteInOneTick) {
  BehaviorTreeFactory f;
  Tree repeat = f.createTreeFromText(wrap(R"(<Repeat num_cycles="5000"><Script code="n := 1"/></Repeat>)"));
  EXPECT_EQ(repeat.tickOnce(), NodeStatus::Success);  // 4999 re-ticks, well inside the bound
  // A Repeat forever of a synchronous child: BT.CPP's tickOnce() never returns; ours reports it.
  Tree forever = f.createTreeFromText(wrap(R"(<Repeat num_cycles="-1"><AlwaysSuccess/></Repeat>)"));
  EXPECT_TRUE(contains(errorOf([&] { forever.tickOnce(); }), "re-tick limit"));
  // tickExactlyOnce never re-ticks.
  EXPECT_EQ(forever.tickExactlyOnce(), NodeStatus::Running);
}

TEST(BtCppSemantics, ARepeatOf200000SynchronousCyclesCompletesInOneTickOnce) {
  // BT.CPP's tickOnce() re-ticks on every wake-up with no bound, so this finishes in one call
  // (199,999 re-ticks). Ours does too: the bound is far above it.
  static_assert(Tree::kMaxWakeUpTicks >= 200000);
  BehaviorTreeFactory f;
  Tree t = f.createTreeFromText(wrap(R"(<Sequence><Script code="n := 0"/><Repeat num_cycles="200000"><Script code="n += 1"/></Repeat></Sequence>)"));
  EXPECT_EQ(t.tickOnce(), NodeStatus::Success);
  EXPECT_EQ(t.rootBlackboard()->get<int>("n"), 200000);
}

TEST(BtCppSemantics, TheReTickLimitMessageNamesTheLimitAndTheRunningNodesNotACause) {
  // Endless loops of synchronous children, where nothing is reactive: the message names the
  // limit and what was running, and guesses at no cause.
  BehaviorTreeFactory f;
  for (const char* body : {R"(<Repeat name="forever" num_cycles="-1"><AlwaysSuccess/></Repeat>)",
                           R"(<RetryUntilSuccessful name="forever" num_attempts="-1"><AlwaysFailure/></RetryUntilSuccessful>)"}) {
    Tree t = f.createTreeFromText(wrap(body));
    const std::string e = errorOf([&] { t.tickOnce(); });
    EXPECT_TRUE(contains(e, "tickOnce: the re-tick limit Tree::kMaxWakeUpTicks (" + std::to_string(Tree::kMaxWakeUpTicks) + ") was reached within one tickOnce")) << e;
    EXPECT_TRUE(contains(e, "still running: forever (")) << e;
    EXPECT_TRUE(contains(e, "the tree was halted")) << e;
    EXPECT_FALSE(contains(e, "reactive") || contains(e, "livelock") || contains(e, "async")) << e;
    for (const auto& n : t.nodes()) EXPECT_EQ(n->status(), NodeStatus::Idle) << n->fullPath();
  }
}

TEST(BtCppSemantics, TwoAsyncSequencesOneUnderAWrapperPassCreationAndHitTheReTickLimit) {
  // BT.CPP's creation check looks at the ReactiveSequence's direct children only, and so does
  // ours: an AsyncSequence under an Inverter is not counted. At run time the two restart each
  // other (the first yields, fails through the Inverter to SUCCESS, the second yields and the
  // ReactiveSequence halts the first), which BT.CPP spins on and the bound stops.
  BehaviorTreeFactory f;
  auto s = registerTestLeaves(f);
  (*s)["fails"].result = NodeStatus::Failure;
  Tree t = f.createTreeFromText(wrap(R"(<ReactiveSequence>
      <Inverter><AsyncSequence name="wrapped"><Cond id="a"/><Cond id="fails"/></AsyncSequence></Inverter>
      <AsyncSequence name="direct"><Cond id="b"/><Cond id="c"/></AsyncSequence>
    </ReactiveSequence>)"));
  const std::string e = errorOf([&] { t.tickOnce(); });
  EXPECT_TRUE(contains(e, "re-tick limit Tree::kMaxWakeUpTicks")) << e;
  EXPECT_TRUE(contains(e, "AsyncSequence")) << e;
  EXPECT_EQ((*s)["c"].ticks, 0);  // the second never got past its first child
  for (const auto& n : t.nodes()) EXPECT_EQ(n->status(), NodeStatus::Idle) << n->fullPath();
}

// ---- 2. SubTree literals beside _autoremap ----------------------------------------------------

TEST(BtCppSemantics, SubTreeLiteralWinsOverAutoremap) {
  // gtest_subtree's SubtreePlusB.
  BehaviorTreeFactory f;
  auto said = registerSay(f);
  f.registerBehaviorTreeFromText(R"(<root BTCPP_format="4">
    <BehaviorTree ID="MainTree">
      <Sequence>
        <Script code="myParam = 'Hello World'; param3 = 'Auto remapped'"/>
        <SubTree ID="mySubtree" _autoremap="1" param1="{myParam}" param2="Straight Talking"/>
      </Sequence>
    </BehaviorTree>
    <BehaviorTree ID="mySubtree">
      <Sequence><Say message="{param1}"/><Say message="{param2}"/><Say message="{param3}"/></Sequence>
    </BehaviorTree>
  </root>)");
  Tree t = f.createTree("MainTree");
  ASSERT_EQ(t.tickWhileRunning({}), NodeStatus::Success);
  EXPECT_EQ(*said, (std::vector<std::string>{"Hello World", "Straight Talking", "Auto remapped"}));
  EXPECT_FALSE(t.rootBlackboard()->getEntry("param2"));  // the literal stayed in the subtree
}

TEST(BtCppSemantics, SubTreeLiteralsAndAutoremapAcrossTwoLevels) {
  // gtest_subtree's RemappingIssue696.
  BehaviorTreeFactory f;
  auto said = registerSay(f);
  f.registerBehaviorTreeFromText(R"(<root BTCPP_format="4">
    <BehaviorTree ID="Subtree1">
      <Sequence><Say message="{msg1}"/><Say message="{msg2}"/></Sequence>
    </BehaviorTree>
    <BehaviorTree ID="Subtree2">
      <Sequence>
        <SubTree ID="Subtree1" msg1="foo1" _autoremap="true"/>
        <SubTree ID="Subtree1" msg1="foo2" _autoremap="true"/>
      </Sequence>
    </BehaviorTree>
    <BehaviorTree ID="MainTree"><SubTree ID="Subtree2" msg2="bar"/></BehaviorTree>
  </root>)");
  Tree t = f.createTree("MainTree");
  ASSERT_EQ(t.tickWhileRunning({}), NodeStatus::Success);
  EXPECT_EQ(*said, (std::vector<std::string>{"foo1", "bar", "foo2", "bar"}));
  EXPECT_TRUE(t.rootBlackboard()->keys().empty());
}

TEST(BtCppSemantics, SubTreeLiteralWinsOverAutoremapForATypedPort) {
  // A number literal (stored as an int) read by an int port, with the parent holding the same key.
  BehaviorTreeFactory f;
  Tree t = f.createTreeFromText(R"(<root BTCPP_format="4" main_tree_to_execute="Main">
    <BehaviorTree ID="Main">
      <Sequence><Script code="n := 7"/><SubTree ID="Sub" n="3" _autoremap="true"/></Sequence>
    </BehaviorTree>
    <BehaviorTree ID="Sub"><Repeat num_cycles="{n}"><Script code="count := 1"/></Repeat></BehaviorTree>
  </root>)");
  ASSERT_EQ(t.tickWhileRunning({}), NodeStatus::Success);
  EXPECT_EQ(t.rootBlackboard()->get<int>("n"), 7);
  EXPECT_EQ(t.subtrees()[1].blackboard->get<int>("n"), 3);
}

// ---- 3. createTreeFromText sees the trees registered before ----------------------------------

TEST(BtCppSemantics, CreateTreeFromTextUsesTreesRegisteredEarlier) {
  const auto dir = std::filesystem::temp_directory_path() / "brigade_bt_registered_earlier";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "sub.xml") << R"(<root BTCPP_format="4"><BehaviorTree ID="FromFile"><Script code="file := 1"/></BehaviorTree></root>)";
  BehaviorTreeFactory f;
  f.registerBehaviorTreeFromFile(dir / "sub.xml");
  f.registerBehaviorTreeFromText(R"(<root BTCPP_format="4"><BehaviorTree ID="FromText"><Script code="text := 1"/></BehaviorTree></root>)");
  Tree t = f.createTreeFromText(R"(<root BTCPP_format="4">
    <BehaviorTree ID="Main"><Sequence><SubTree ID="FromFile" _autoremap="true"/><SubTree ID="FromText" _autoremap="true"/></Sequence></BehaviorTree>
  </root>)");
  ASSERT_EQ(t.tickWhileRunning({}), NodeStatus::Success);
  EXPECT_EQ(t.rootBlackboard()->get<int>("file"), 1);
  EXPECT_EQ(t.rootBlackboard()->get<int>("text"), 1);
  // The new document's own tree is the one created, not the first document's.
  EXPECT_EQ(t.subtrees().front().tree_id, "Main");
  // A later document may redefine a tree; several trees and no main_tree_to_execute is an error.
  Tree again = f.createTreeFromText(R"(<root BTCPP_format="4"><BehaviorTree ID="FromText"><AlwaysFailure/></BehaviorTree></root>)");
  EXPECT_EQ(again.tickOnce(), NodeStatus::Failure);
  const std::string e = errorOf([&] {
    f.createTreeFromText(R"(<root BTCPP_format="4"><BehaviorTree ID="X"><AlwaysSuccess/></BehaviorTree><BehaviorTree ID="Y"><AlwaysSuccess/></BehaviorTree></root>)");
  });
  EXPECT_TRUE(contains(e, "main_tree_to_execute")) << e;
  // createTreeFromFile too.
  std::ofstream(dir / "main.xml") << R"(<root BTCPP_format="4"><BehaviorTree ID="FileMain"><SubTree ID="FromText"/></BehaviorTree></root>)";
  EXPECT_EQ(f.createTreeFromFile(dir / "main.xml").tickOnce(), NodeStatus::Failure);
  std::filesystem::remove_all(dir);
}

TEST(BtCppSemantics, UnnamedTreesOfSeveralDocumentsShareOneCounter) {
  // BT.CPP's parser numbers trees without an ID BehaviorTree_0, _1, ... across every document
  // it loads (until clearRegisteredBehaviorTrees), so a later unnamed tree never replaces one.
  BehaviorTreeFactory f;
  f.registerBehaviorTreeFromText(R"(<root BTCPP_format="4"><BehaviorTree><Script code="a := 1"/></BehaviorTree></root>)");
  EXPECT_EQ(f.registeredBehaviorTrees(), std::vector<std::string>{"BehaviorTree_0"});
  EXPECT_EQ(f.mainTreeId(), "BehaviorTree_0");
  Tree b = f.createTreeFromText(R"(<root BTCPP_format="4"><BehaviorTree><Script code="b := 1"/></BehaviorTree></root>)");
  EXPECT_EQ(b.subtrees().front().tree_id, "BehaviorTree_1");  // the new document's tree is created
  ASSERT_EQ(b.tickOnce(), NodeStatus::Success);
  EXPECT_TRUE(b.rootBlackboard()->getEntry("b"));
  EXPECT_EQ(f.registeredBehaviorTrees(), (std::vector<std::string>{"BehaviorTree_0", "BehaviorTree_1"}));
  // The first one is still there, by its name and as the main tree (its document was kept).
  for (const std::string& id : {std::string("BehaviorTree_0"), std::string()}) {
    Tree a = f.createTree(id);
    ASSERT_EQ(a.tickOnce(), NodeStatus::Success);
    EXPECT_TRUE(a.rootBlackboard()->getEntry("a")) << id;
    EXPECT_FALSE(a.rootBlackboard()->getEntry("b")) << id;
  }
  // Clearing the registered trees restarts the numbering, as BT.CPP's clearInternalState.
  f.clearRegisteredBehaviorTrees();
  f.registerBehaviorTreeFromText(R"(<root BTCPP_format="4"><BehaviorTree><AlwaysFailure/></BehaviorTree></root>)");
  EXPECT_EQ(f.registeredBehaviorTrees(), std::vector<std::string>{"BehaviorTree_0"});
  EXPECT_EQ(f.createTree("BehaviorTree_0").tickOnce(), NodeStatus::Failure);
}

// ---- 4. the type lock ---------------------------------------------------------------------------

class AnyPorts : public SyncActionNode {
 public:
  using SyncActionNode::SyncActionNode;
  static PortsList providedPorts() { return {InputPort("in"), OutputPort("out")}; }

 protected:
  NodeStatus tick() override {
    if (auto r = setOutput("out", 42); !r) throw Error(r.error());  // a typed (int) write
    return NodeStatus::Success;
  }
};

TEST(BtCppSemantics, AnUntypedEntryIsLockedByTheFirstTypedSet) {
  BehaviorTreeFactory f;
  f.registerNodeType<AnyPorts>("AnyPorts");
  auto bb = Blackboard::create();
  Tree t = f.createTreeFromText(wrap(R"(<AnyPorts in="{k}"/>)"), bb);
  ASSERT_TRUE(bb->getEntry("k"));
  EXPECT_FALSE(bb->getEntry("k")->type->strongly_typed);  // created untyped with the tree
  bb->set("k", 42);
  EXPECT_EQ(bb->getEntry("k")->type->name, "int");
  const std::string e = errorOf([&] { bb->set("k", std::string("hello")); });
  EXPECT_TRUE(contains(e, "Blackboard::set(k)") && contains(e, "[int]")) << e;
  EXPECT_EQ(bb->get<int>("k"), 42);  // nothing half-written
  EXPECT_THROW(bb->set("k", 3.14), ConversionError);
  bb->set("k", std::string("7"));  // a string that parses is converted, as BT.CPP's parseString
  EXPECT_EQ(bb->getEntry("k")->value, Value(7));
}

TEST(BtCppSemantics, SetRulesForNewEntries) {
  // gtest_port_type_rules, rules 4 and 5.
  auto bb = Blackboard::create();
  bb->set("s", std::string("42"));
  EXPECT_FALSE(bb->getEntry("s")->type->strongly_typed);  // a string creates an untyped entry
  bb->set("s", 42);
  EXPECT_EQ(bb->getEntry("s")->type->name, "int");  // ... which the first typed set locks
  bb->set("i", 42);
  EXPECT_THROW(bb->set("i", std::string("hello")), ConversionError);
  EXPECT_THROW(bb->set("i", 3.14), ConversionError);
  bb->set<std::uint8_t>("u", 100);
  EXPECT_NO_THROW(bb->set("u", 50));  // a safe numeric cast
  EXPECT_THROW(bb->set("u", 300), ConversionError);
  EXPECT_THROW(bb->set("u", -1), ConversionError);
}

TEST(BtCppSemantics, ATypedSetOutputLocksAnUntypedEntryForScriptsToo) {
  BehaviorTreeFactory f;
  f.registerNodeType<AnyPorts>("AnyPorts");
  Tree t = f.createTreeFromText(wrap(R"(<Sequence><AnyPorts out="{k}"/><Script code="k = 'text'"/></Sequence>)"));
  const std::string e = errorOf([&] { t.tickOnce(); });
  EXPECT_TRUE(contains(e, "[k]") && contains(e, "int")) << e;
  EXPECT_EQ(t.rootBlackboard()->get<int>("k"), 42);
}

class StringPorts : public SyncActionNode {
 public:
  using SyncActionNode::SyncActionNode;
  static PortsList providedPorts() { return {InputPort<std::string>("text"), OutputPort<std::string>("out")}; }

 protected:
  NodeStatus tick() override {
    if (auto r = setOutput("out", 42); !r) throw Error(r.error());  // an int into a string port
    return NodeStatus::Success;
  }
};

TEST(BtCppSemantics, ANumberWrittenIntoAStringEntryIsKeptAsItsText) {
  // A deliberate difference (docs/bt.md, "Type lock"): BT.CPP's set<int> on an entry declared
  // std::string throws "once declared, the type of a port shall not change"; here the number is
  // stored as its text and the entry stays a std::string, since every port may read and write
  // string entries.
  BehaviorTreeFactory f;
  f.registerNodeType<StringPorts>("StringPorts");
  auto bb = Blackboard::create();
  Tree t = f.createTreeFromText(wrap(R"(<StringPorts text="{s}" out="{o}"/>)"), bb);
  ASSERT_TRUE(bb->getEntry("s"));
  EXPECT_EQ(bb->getEntry("s")->type->name, "std::string");
  EXPECT_TRUE(bb->getEntry("s")->type->strongly_typed);
  EXPECT_NO_THROW(bb->set("s", 42));
  EXPECT_EQ(bb->getEntry("s")->value, Value(std::string("42")));
  EXPECT_EQ(bb->getEntry("s")->type->name, "std::string");
  EXPECT_EQ(bb->get<std::string>("s"), "42");
  bb->set("s", 2.5);
  EXPECT_EQ(bb->get<std::string>("s"), "2.5");
  // A node's typed setOutput does the same.
  ASSERT_EQ(t.tickOnce(), NodeStatus::Success);
  EXPECT_EQ(bb->getEntry("o")->value, Value(std::string("42")));
  // An entry locked to std::string by a set<std::string> takes numbers the same way.
  bb->set("t", std::string("x"));
  bb->set("t", std::string("y"));  // the first typed set on the untyped entry locks it
  EXPECT_EQ(bb->getEntry("t")->type->name, "std::string");
  EXPECT_NO_THROW(bb->set("t", 7));
  EXPECT_EQ(bb->get<std::string>("t"), "7");
}

// ---- 5. names BT.CPP refuses --------------------------------------------------------------------

TEST(BtCppSemantics, InvalidTreeAndSubTreeIdsAreRefusedWithTheirLine) {
  BehaviorTreeFactory f;
  auto refused = [&](const std::string& id) {
    return errorOf([&] { f.createTreeFromText("<root BTCPP_format=\"4\">\n<BehaviorTree ID=\"" + id + "\">\n<AlwaysSuccess/></BehaviorTree></root>"); });
  };
  for (const char* bad : {"Root", "root", "Main Tree", "Main.Tree", "a/b", "x:y"}) EXPECT_TRUE(contains(refused(bad), "<text>:2: <BehaviorTree ID=")) << bad << ": " << refused(bad);
  EXPECT_TRUE(contains(refused("Root"), "'Root' is a reserved name"));
  EXPECT_TRUE(contains(refused("Main Tree"), "forbidden character ' '"));
  EXPECT_TRUE(contains(refused("Main.Tree"), "forbidden character '.'"));
  for (const char* good : {"MainTree", "My_Main_Tree", "ROOT", "kebab-case", "检查门", "Türöffner", "1st"}) EXPECT_EQ(refused(good), "no error") << good;
  // A SubTree's ID (its tree's definition may be elsewhere, or missing).
  const std::string sub = errorOf([&] {
    f.createTreeFromText("<root BTCPP_format=\"4\" main_tree_to_execute=\"M\">\n<BehaviorTree ID=\"M\">\n<SubTree ID=\"Sub Tree\"/></BehaviorTree></root>");
  });
  EXPECT_TRUE(contains(sub, "<text>:3: <SubTree ID=\"Sub Tree\">: the name 'Sub Tree' contains the forbidden character ' '")) << sub;
  // Instance names are attribute values: spaces and periods are fine.
  EXPECT_EQ(f.createTreeFromText(wrap(R"(<Sequence name="my sequence.1"><AlwaysSuccess name="node.name"/></Sequence>)")).tickOnce(), NodeStatus::Success);
  // Node types: a registered ID must be a valid name, and <Root/> is refused as reserved.
  EXPECT_THROW(f.registerSimpleAction("My.Action", [](TreeNode&) { return NodeStatus::Success; }), Error);
  EXPECT_THROW(f.registerSimpleAction("root", [](TreeNode&) { return NodeStatus::Success; }), Error);
  EXPECT_TRUE(contains(errorOf([&] { f.createTreeFromText(wrap("\n<Root/>")); }), "<text>:2: <Root>: 'Root' is a reserved name"));
}

TEST(BtCppSemantics, InvalidPortNamesAreRefusedWithTheirLine) {
  BehaviorTreeFactory f;
  auto model = [&](const std::string& port) {
    return errorOf([&] {
      f.createTreeFromText("<root BTCPP_format=\"4\" main_tree_to_execute=\"Main\">\n<BehaviorTree ID=\"Main\"><AlwaysSuccess/></BehaviorTree>\n"
                           "<TreeNodesModel><SubTree ID=\"MySubTree\">\n<input_port name=\"" +
                           port + "\"/></SubTree></TreeNodesModel></root>");
    });
  };
  EXPECT_TRUE(contains(model("input value"), "<text>:4: <SubTree ID=\"MySubTree\"> model: the port name 'input value' contains the forbidden character ' '")) << model("input value");
  EXPECT_TRUE(contains(model("ID"), "<text>:4:") && contains(model("ID"), "reserved attribute")) << model("ID");
  EXPECT_TRUE(contains(model("_skipIf"), "reserved attribute"));
  EXPECT_TRUE(contains(model("1port"), "cannot start with a digit"));
  EXPECT_TRUE(contains(model("a.b"), "forbidden character '.'"));
  EXPECT_EQ(model("input_value"), "no error");
  // Ports of a node type (providedPorts, or a TreeNodesModel registered as stubs).
  EXPECT_THROW(f.registerSimpleAction("A", [](TreeNode&) { return NodeStatus::Success; }, {InputPort("2nd")}), Error);
  EXPECT_THROW(f.registerSimpleAction("B", [](TreeNode&) { return NodeStatus::Success; }, {InputPort("name")}), Error);
  const std::string stub = errorOf([&] { f.registerStubsFromModel("<root BTCPP_format=\"4\"><TreeNodesModel>\n<Action ID=\"C\"><input_port name=\"1port\"/></Action></TreeNodesModel></root>", "nodes.xml"); });
  EXPECT_TRUE(contains(stub, "nodes.xml:2:") && contains(stub, "'1port' is not an allowed port name")) << stub;
}

}  // namespace
}  // namespace brigade::bt
