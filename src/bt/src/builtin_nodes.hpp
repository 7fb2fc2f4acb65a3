#pragma once
// Registration of BT.CPP's built-in nodes (one function per family, each in its own file).

namespace brigade::bt {
class BehaviorTreeFactory;
void registerControlNodes(BehaviorTreeFactory& f);
void registerDecoratorNodes(BehaviorTreeFactory& f);
void registerLeafNodes(BehaviorTreeFactory& f);
/// BT.CPP's comparison of a Switch variable with a case: as strings, then as integers (or
/// scripting enums), then as reals within float epsilon.
bool switchCaseMatches(const std::string& variable, const std::string& value, const ScriptEnums* enums);
}  // namespace brigade::bt

#include <functional>
#include <memory>
#include <string>

#include "brigade/bt/tree_node.hpp"

namespace brigade::bt {
/// Registers a built-in node type (marked builtin, so exported models leave it out) whose nodes
/// report `id` as their registration ID.
void registerBuiltin(BehaviorTreeFactory& f, NodeKind kind, const std::string& id, PortsList ports, std::string description,
                     std::function<std::unique_ptr<TreeNode>(const std::string&, NodeConfig)> make);
/// BT.CPP's error for a child that returned IDLE.
[[noreturn]] void idleChild(const TreeNode& node);
/// A Sequence (BT.CPP's semantics) without a registration ID, for stubs of control nodes.
std::unique_ptr<TreeNode> makeSequenceNode(const std::string& name, NodeConfig config);
/// The key a node's `entry` port names ({key} or a plain key), for the entry-updated nodes;
/// throws when the port is missing.
std::string entryKeyOf(const TreeNode& node);
/// The node that stands for a <SubTree> instance: it ticks the subtree's root as its child.
std::unique_ptr<TreeNode> makeSubTreeNode(const std::string& name, NodeConfig config);
}  // namespace brigade::bt
