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

#include <memory>
#include <string>

#include "brigade/bt/tree_node.hpp"

namespace brigade::bt {
/// The node that stands for a <SubTree> instance: it ticks the subtree's root as its child.
std::unique_ptr<TreeNode> makeSubTreeNode(const std::string& name, NodeConfig config, const std::string& subtree_id);
}  // namespace brigade::bt
