// brigade bt: check behaviour trees (BehaviorTree.CPP v4 XML) and print the node model.
#include <iostream>

#include <fmt/format.h>

#include "brigade/bt/factory.hpp"
#include "brigade/tasks/task_nodes.hpp"
#include "commands.hpp"

namespace brigade::app {

namespace {

/// A factory with Brigade's node types (the built-ins and the mission nodes, not connected to a
/// robot) and the given models as stubs.
std::unique_ptr<bt::BehaviorTreeFactory> makeFactory(const std::vector<std::string>& models) {
  auto f = std::make_unique<bt::BehaviorTreeFactory>();
  tasks::registerMissionNodes(*f, nullptr);
  for (const auto& m : models) f->registerStubsFromModelFile(m, /*replace=*/true);
  return f;
}

}  // namespace

void addBtCommand(CLI::App& app, Action& action) {
  auto* bt = app.add_subcommand("bt", "Behaviour trees: validate BehaviorTree.CPP v4 XML, print the node model");
  bt->require_subcommand(1);

  struct ValidateOptions {
    std::string file;
    std::vector<std::string> models;
    bool json = false;
  };
  auto vo = std::make_shared<ValidateOptions>();
  auto* validate = bt->add_subcommand("validate", "Load a tree file (and its includes), create every tree in it and report the first error");
  validate->add_option("file", vo->file, "BehaviorTree.CPP v4 XML file")->required();
  validate->add_option("--model", vo->models, "TreeNodesModel XML whose nodes are registered as stubs, replacing Brigade's own of the same name (repeatable)");
  validate->add_flag("--json", vo->json, "print the result as JSON");
  validate->callback([vo, &action] {
    action = [vo] {
      nlohmann::json out{{"file", vo->file}};
      std::vector<std::string> warnings;
      std::size_t nodes = 0;
      std::vector<std::string> trees;
      std::string error;
      std::string main_tree;
      std::unique_ptr<bt::BehaviorTreeFactory> f;
      try {
        f = makeFactory(vo->models);
        f->registerBehaviorTreeFromFile(vo->file);
        main_tree = f->mainTreeId();
        trees = f->registeredBehaviorTrees();
        // The main tree first (it is what runs), then every other tree on its own.
        std::vector<std::string> order;
        if (!main_tree.empty()) order.push_back(main_tree);
        for (const auto& t : trees)
          if (t != main_tree) order.push_back(t);
        for (const auto& t : order) {
          bt::Tree tree = f->createTree(t);
          if (t == order.front()) nodes = tree.nodes().size();
        }
      } catch (const Error& e) {
        error = e.what();
      }
      if (f) warnings = f->warnings();
      if (error.empty() && main_tree.empty() && trees.size() > 1)
        warnings.push_back(fmt::format("{}: no main_tree_to_execute and {} trees: a tree must be named to be created", vo->file, trees.size()));
      const bool valid = error.empty();
      if (vo->json) {
        out["valid"] = valid;
        out["main_tree"] = main_tree;
        out["trees"] = trees;
        out["nodes"] = nodes;
        out["warnings"] = warnings;
        if (!valid) out["error"] = error;
        printJson(out);
      } else {
        for (const auto& w : warnings) std::cerr << w << "\n";
        if (valid)
          std::cout << fmt::format("{}: valid: {} tree{}, main tree '{}' with {} nodes\n", vo->file, trees.size(), trees.size() == 1 ? "" : "s", main_tree, nodes);
        else
          std::cerr << "brigade: error: " << error << "\n";
      }
      return valid ? 0 : 1;
    };
  });

  struct NodesOptions {
    bool builtins = false;
    std::vector<std::string> models;
  };
  auto no = std::make_shared<NodesOptions>();
  auto* nodes = bt->add_subcommand("nodes", "Print the TreeNodesModel of Brigade's node types, for Groot2");
  nodes->add_flag("--builtins", no->builtins, "include BehaviorTree.CPP's built-in nodes");
  nodes->add_option("--model", no->models, "also register the nodes of this TreeNodesModel (repeatable)");
  nodes->callback([no, &action] {
    action = [no] {
      std::cout << makeFactory(no->models)->exportModel(no->builtins) << "\n";
      return 0;
    };
  });
}

}  // namespace brigade::app
