#include "brigade/bt/factory.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <unordered_set>

#include <fmt/format.h>
#include <tinyxml2.h>

#include "builtin_nodes.hpp"

namespace brigade::bt {

namespace xml = tinyxml2;

namespace {

constexpr int kMaxDepth = 256;

/// A stub for an action, condition or decorator known only from a TreeNodesModel (controls are
/// stubbed by a Sequence).
class StubNode : public TreeNode {
 public:
  StubNode(const std::string& name, NodeConfig config, NodeKind kind) : TreeNode(name, std::move(config)), kind_(kind) {}
  NodeKind kind() const override { return kind_; }

 protected:
  NodeStatus tick() override {
    if (kind_ != NodeKind::Decorator) return NodeStatus::Success;
    setStatus(NodeStatus::Running);
    return children_.front()->executeTick();
  }
  void halt() override {
    for (auto* c : children_) {
      if (c->status() == NodeStatus::Running) c->haltNode();
      c->resetStatus();
    }
  }

 private:
  NodeKind kind_;
};

std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TreeError(fmt::format("{}: cannot open the file", path.string()));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

// ---- Tree --------------------------------------------------------------------------------------

Tree::Tree() : context_(std::make_unique<TreeContext>()) {}
Tree::Tree(Tree&&) noexcept = default;
Tree& Tree::operator=(Tree&&) noexcept = default;
Tree::~Tree() {
  if (context_) {
    context_->observers.clear();
    try {
      haltTree();
    } catch (...) {
      // halting during destruction must not throw
    }
  }
}

NodeStatus Tree::tickRoot(bool exactly_once) {
  TreeNode* root = rootNode();
  if (!root) throw Error("the tree is empty");
  context_->wake_up = false;
  NodeStatus s = root->executeTick();
  std::size_t reticks = 0;
  while (!exactly_once && s == NodeStatus::Running && context_->wake_up) {
    if (++reticks > kMaxWakeUpTicks) throw reTickLimitReached();
    context_->wake_up = false;
    s = root->executeTick();
  }
  if (isCompleted(s)) root->resetStatus();
  return s;
}

Error Tree::reTickLimitReached() {
  // Name the innermost running nodes (the ones asking to be woken up), then stop everything.
  std::string running;
  std::size_t shown = 0;
  for (const auto& n : nodes_) {
    if (n->status() != NodeStatus::Running) continue;
    const bool leafmost = std::none_of(n->children().begin(), n->children().end(), [](const TreeNode* c) { return c->status() == NodeStatus::Running; });
    if (!leafmost) continue;
    if (shown++ < 4) running += fmt::format("{}{} ({})", running.empty() ? "" : ", ", n->fullPath(), n->registrationId());
  }
  haltTree();
  return Error(fmt::format("tickOnce: the re-tick limit Tree::kMaxWakeUpTicks ({}) was reached within one tickOnce (the tree asked to be ticked "
                           "again at once that many times without completing); still running: {}; the tree was halted",
                           kMaxWakeUpTicks, running.empty() ? "none" : running));
}

NodeStatus Tree::tickOnce() { return tickRoot(false); }
NodeStatus Tree::tickExactlyOnce() { return tickRoot(true); }

NodeStatus Tree::tickWhileRunning(const std::function<void()>& wait) {
  NodeStatus s = tickOnce();
  while (s == NodeStatus::Running) {
    if (wait) wait();
    s = tickOnce();
  }
  return s;
}

void Tree::haltTree() {
  TreeNode* root = rootNode();
  if (!root) return;
  if (root->status() == NodeStatus::Running) root->haltNode();
  root->resetStatus();
}

void Tree::addObserver(StatusObserver* o) { context_->observers.push_back(o); }
void Tree::removeObserver(StatusObserver* o) {
  auto& v = context_->observers;
  v.erase(std::remove(v.begin(), v.end(), o), v.end());
}

// ---- the factory's state -------------------------------------------------------------------------

struct LoadedDocument {
  std::filesystem::path path;  ///< empty for text
  std::unique_ptr<xml::XMLDocument> doc;
};

struct TreeSource {
  const xml::XMLElement* element = nullptr;
  const LoadedDocument* document = nullptr;
};

struct BehaviorTreeFactory::Impl {
  std::map<std::string, NodeManifest, std::less<>> manifests;  // what users see
  struct Registered {
    std::shared_ptr<const NodeManifest> manifest;  ///< shared with the trees created from it
    Builder builder;
  };
  struct Hash {
    using is_transparent = void;
    std::size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
  };
  std::unordered_map<std::string, Registered, Hash, std::equal_to<>> registered;
  std::shared_ptr<ScriptEnums> enums = std::make_shared<ScriptEnums>();
  std::vector<std::unique_ptr<LoadedDocument>> documents;
  std::map<std::string, TreeSource, std::less<>> trees;
  std::map<std::string, PortsList, std::less<>> subtree_models;
  std::string main_tree;
  bool have_main = false;
  /// Names BehaviorTree_<n> for trees without an ID: one counter for every document loaded (as
  /// BT.CPP's parser), so an unnamed tree never replaces an earlier document's; reset on clear.
  int unnamed_trees = 0;
  /// The tree the last top-level document asks for: its main_tree_to_execute, or its only tree
  /// ("" when it has several and names none), as BT.CPP's createTreeFromText resolves it.
  std::string last_main;
  /// What createTreeFrom{Text,File} creates: never the main tree of an earlier document.
  std::string lastMainTree(const std::string& source) const {
    if (!last_main.empty()) return last_main;
    if (trees.size() == 1) return trees.begin()->first;
    throw TreeError(fmt::format("{}: [main_tree_to_execute] was not specified correctly: the document has several trees and names none", source));
  }
  std::vector<std::string> warnings;

  void load(std::unique_ptr<LoadedDocument> doc, std::vector<std::filesystem::path>& stack, bool first);
  void verify(const LoadedDocument& d);
  std::string where(const LoadedDocument* d, int line) const {
    const std::string file = d && !d->path.empty() ? d->path.string() : "<text>";
    return line > 0 ? fmt::format("{}:{}", file, line) : file;
  }
};

// ---- tree creation -----------------------------------------------------------------------------

class TreeBuilder {
 public:
  TreeBuilder(BehaviorTreeFactory::Impl& f, Tree& tree) : f_(f), tree_(tree) {}

  void build(const std::string& tree_id, Blackboard::Ptr bb) {
    tree_.context_->enums = f_.enums.get();
    tree_.keep_alive_.push_back(f_.enums);
    std::vector<std::string> ancestors;
    subtree(tree_id, "", std::move(bb), nullptr, ancestors, nullptr, 0);
  }

 private:
  [[noreturn]] void fail(const LoadedDocument* d, const xml::XMLElement* e, const std::string& what) const {
    throw TreeError(fmt::format("{}: {}", f_.where(d, e ? e->GetLineNum() : 0), what));
  }

  void subtree(const std::string& id, const std::string& instance, Blackboard::Ptr bb, TreeNode* parent, std::vector<std::string>& ancestors,
               const LoadedDocument* caller_doc, int caller_line) {
    if (std::find(ancestors.begin(), ancestors.end(), id) != ancestors.end())
      throw TreeError(fmt::format("{}: Recursive behavior tree cycle detected: tree '{}' references itself (directly or indirectly)", f_.where(caller_doc, caller_line), id));
    auto it = f_.trees.find(id);
    if (it == f_.trees.end()) {
      std::string known;
      for (const auto& [k, v] : f_.trees) known += (known.empty() ? "" : ", ") + k;
      throw TreeError(fmt::format("{}: Can't find a tree with name: {} (loaded: {})", f_.where(caller_doc, caller_line), id, known.empty() ? "none" : known));
    }
    ancestors.push_back(id);
    tree_.subtrees_.push_back(Tree::Subtree{instance, id, bb, {}});
    const std::size_t sub_index = tree_.subtrees_.size() - 1;
    const TreeSource& src = it->second;
    const xml::XMLElement* root = src.element->FirstChildElement();
    if (!root) fail(src.document, src.element, fmt::format("The tag <BehaviorTree> with ID '{}' must have exactly 1 child", id));
    node(root, src.document, bb, parent, instance.empty() ? "" : instance + "/", sub_index, ancestors, 0);
    ancestors.pop_back();
  }

  void node(const xml::XMLElement* e, const LoadedDocument* doc, const Blackboard::Ptr& bb, TreeNode* parent, const std::string& prefix, std::size_t sub_index,
            std::vector<std::string>& ancestors, int depth) {
    if (depth > kMaxDepth) fail(doc, e, fmt::format("Maximum XML nesting depth exceeded (limit: {}). The XML is too deeply nested.", kMaxDepth));
    const std::string tag = e->Name();
    const char* id_attr = e->Attribute("ID");
    const auto generic = parseNodeKind(tag);
    std::string type_id;
    if (generic) {
      if (!id_attr || !*id_attr) fail(doc, e, fmt::format("The tag <{}> must have the attribute [ID]", tag));
      type_id = id_attr;
    } else {
      if (id_attr) fail(doc, e, fmt::format("Attribute [ID] is not allowed in <{}>", tag));
      type_id = tag;
    }
    const char* name_attr = e->Attribute("name");
    const std::string instance_name = name_attr ? name_attr : type_id;
    int children = 0;
    for (auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) ++children;

    const auto uid = static_cast<std::uint16_t>(tree_.nodes_.size() + 1);
    if (tree_.nodes_.size() >= 65535) fail(doc, e, "a tree may have at most 65535 nodes");
    NodeConfig config;
    config.blackboard = bb;
    config.context = tree_.context_.get();
    config.uid = uid;
    config.path = prefix + instance_name;
    if (type_id == instance_name) config.path += "::" + std::to_string(uid);
    // How messages name this node (built only when there is something to say).
    auto describe = [&] { return fmt::format("<{}{}>", tag, name_attr ? fmt::format(" name=\"{}\"", name_attr) : (generic ? fmt::format(" ID=\"{}\"", type_id) : "")); };

    if (generic && *generic == NodeKind::SubTree) {
      subtreeNode(e, doc, bb, parent, prefix, sub_index, ancestors, std::move(config), type_id, instance_name, children, describe());
      return;
    }
    auto mit = f_.registered.find(type_id);
    if (mit == f_.registered.end()) {
      // Registered IDs are valid names, so an invalid one can only be found here.
      if (const std::string bad = modelNameError(type_id); !bad.empty()) fail(doc, e, fmt::format("{}: {}", describe(), bad));
      fail(doc, e, "Node not recognized: " + type_id);
    }
    const auto& manifest = mit->second.manifest;
    if (generic && *generic != manifest->kind)
      fail(doc, e, fmt::format("{}: '{}' is registered as a {}, not a {}", describe(), type_id, toString(manifest->kind), tag));
    switch (manifest->kind) {
      case NodeKind::Decorator:
        if (children != 1) fail(doc, e, fmt::format("The node '{}' must have exactly 1 child", type_id));
        break;
      case NodeKind::Control:
        if (children == 0) fail(doc, e, fmt::format("The node '{}' must have 1 or more children", type_id));
        if (type_id == "TryCatch" && children < 2) fail(doc, e, "The node 'TryCatch' must have at least 2 children");
        if (type_id == "ReactiveSequence") checkAsyncChildren(e, doc);
        break;
      default:
        if (children != 0) fail(doc, e, fmt::format("The node '{}' must not have any child", type_id));
    }
    if (std::find(kept_.begin(), kept_.end(), manifest.get()) == kept_.end()) {
      kept_.push_back(manifest.get());
      tree_.keep_alive_.push_back(manifest);
    }
    config.manifest = manifest.get();

    // Attributes: ports (checked against the manifest), conditions, the rest kept aside.
    std::vector<std::pair<std::string, std::string>> port_values;
    for (const xml::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      const std::string an = a->Name();
      const std::string av = a->Value();
      if (isAllowedPortName(an)) {
        const PortInfo* p = manifest->port(an);
        if (!p)
          fail(doc, e, fmt::format("a port with name [{}] is found in the XML ({}) but not in the providedPorts() of its registered node type '{}'", an, describe(), type_id));
        if (!blackboardKey(av, an) && p->type->strongly_typed && p->type->from_string) {
          try {
            p->type->from_string(av);
          } catch (const ConversionError& ex) {
            fail(doc, e, fmt::format("{}: The port with name \"{}\" and value \"{}\" can not be converted to {} ({})", describe(), an, av, p->type->name, ex.what()));
          }
        }
        port_values.emplace_back(an, av);
      } else if (isReservedAttribute(an)) {
        conditionAttribute(config, an, av, doc, e, describe());
      } else if (an != "_uid" && an != "_fullpath") {
        config.other_attributes.emplace_back(an, av);
      }
    }
    for (const auto& p : manifest->ports) {
      const std::string* text = nullptr;
      for (const auto& [k, v] : port_values)
        if (k == p.name) text = &v;
      if (!text && p.has_default && (p.direction != PortDirection::Output || blackboardKey(p.default_value, p.name))) text = &p.default_value;
      if (!text) {
        if (p.required)
          fail(doc, e, fmt::format("{}: missing required input port [{}] ({})", describe(), p.name, p.type->name));
        continue;
      }
      PortBinding b;
      b.info = &p;
      b.name = p.name;
      b.text = *text;
      if (auto key = blackboardKey(*text, p.name)) {
        b.key = std::string(*key);
        try {
          b.entry = &bb->createEntry(b.key, p.type);
        } catch (const Error& ex) {
          fail(doc, e, fmt::format("{}: The creation of the tree failed because {}", describe(), ex.what()));
        }
      } else {
        b.literal = *text;
      }
      config.ports.push_back(std::move(b));
    }

    std::unique_ptr<TreeNode> created;
    try {
      created = mit->second.builder(instance_name, std::move(config));
    } catch (const Error& ex) {
      fail(doc, e, fmt::format("{}: {}", describe(), ex.what()));
    }
    if (created->registrationId().empty()) created->setRegistrationId(type_id);
    TreeNode* raw = created.get();
    tree_.nodes_.push_back(std::move(created));
    tree_.subtrees_[sub_index].nodes.push_back(raw);
    attach(parent, raw);
    for (auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) node(c, doc, bb, raw, prefix, sub_index, ancestors, depth + 1);
  }

  /// BT.CPP's rule: two AsyncSequence children of a ReactiveSequence would halt each other
  /// forever (each yields, and the reactive parent then halts the other).
  void checkAsyncChildren(const xml::XMLElement* e, const LoadedDocument* doc) const {
    int first_line = 0;
    for (auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      const char* id = parseNodeKind(c->Name()) ? c->Attribute("ID") : c->Name();
      if (!id || std::string_view(id) != "AsyncSequence") continue;
      if (first_line == 0) {
        first_line = c->GetLineNum();
        continue;
      }
      fail(doc, e, fmt::format("A ReactiveSequence cannot have more than one async child (AsyncSequence at lines {} and {})", first_line, c->GetLineNum()));
    }
  }

  void conditionAttribute(NodeConfig& config, const std::string& an, const std::string& av, const LoadedDocument* doc, const xml::XMLElement* e, const std::string& desc) {
    auto parse = [&](std::optional<Script>& slot) {
      try {
        slot = Script::parse(av);
      } catch (const ScriptError& ex) {
        fail(doc, e, fmt::format("{}: bad script in {}=\"{}\": {}", desc, an, av, ex.what()));
      }
    };
    for (std::size_t i = 0; i < NodeConditions::kPreNames.size(); ++i)
      if (an == NodeConditions::kPreNames[i]) {
        if (!config.conditions) config.conditions = std::make_unique<NodeConditions>();
        parse(config.conditions->pre[i]);
        return;
      }
    for (std::size_t i = 0; i < NodeConditions::kPostNames.size(); ++i)
      if (an == NodeConditions::kPostNames[i]) {
        if (!config.conditions) config.conditions = std::make_unique<NodeConditions>();
        parse(config.conditions->post[i]);
        return;
      }
  }

  void attach(TreeNode* parent, TreeNode* child) {
    if (!parent) return;
    if (auto* c = dynamic_cast<ControlNode*>(parent)) c->addChild(child);
    else if (auto* d = dynamic_cast<DecoratorNode*>(parent)) d->setChild(child);
    else parent->children_.push_back(child);  // stubs of controls and decorators
  }

  void subtreeNode(const xml::XMLElement* e, const LoadedDocument* doc, const Blackboard::Ptr& bb, TreeNode* parent, const std::string& prefix, std::size_t sub_index,
                   std::vector<std::string>& ancestors, NodeConfig config, const std::string& id, const std::string& instance_name, int children,
                   const std::string& desc) {
    if (children != 0) fail(doc, e, fmt::format("<SubTree> with ID '{}' should not have any child", id));
    if (const std::string bad = modelNameError(id); !bad.empty()) fail(doc, e, fmt::format("{}: {}", desc, bad));
    auto child_bb = Blackboard::create(bb);
    bool autoremap = false;
    std::vector<std::pair<std::string, std::string>> remap;
    for (const xml::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      const std::string an = a->Name();
      std::string av = a->Value();
      if (av == "{=}") av = "{" + an + "}";
      if (an == "_autoremap") {
        try {
          autoremap = detail::parseBool(av);
        } catch (const ConversionError& ex) {
          fail(doc, e, fmt::format("{}: _autoremap: {}", desc, ex.what()));
        }
        continue;
      }
      if (isReservedAttribute(an)) {
        conditionAttribute(config, an, av, doc, e, desc);
        continue;
      }
      if (!isAllowedPortName(an) || an == "_uid" || an == "_fullpath") continue;
      remap.emplace_back(an, av);
    }
    if (auto model = f_.subtree_models.find(id); model != f_.subtree_models.end()) {
      for (const auto& p : model->second) {
        const bool given = std::any_of(remap.begin(), remap.end(), [&](const auto& r) { return r.first == p.name; });
        if (given || autoremap) continue;
        if (!p.has_default)
          fail(doc, e, fmt::format("In the <TreeNodesModel> the <Subtree ID=\"{}\"> is defining a mandatory port called [{}], but you are not remapping it", id, p.name));
        remap.emplace_back(p.name, p.default_value);
      }
    }
    child_bb->enableAutoRemapping(false);
    for (const auto& [port, value] : remap) {
      PortBinding b;
      b.name = port;
      b.text = value;
      if (auto key = blackboardKey(value, port)) {
        child_bb->addSubtreeRemapping(port, std::string(*key));
        b.key = std::string(*key);
      } else {
        // A literal: stored in the subtree's own blackboard, as an int, a double or a string.
        b.literal = value;
        Value v(value);
        std::int64_t i = 0;
        double d = 0;
        const char* first = value.data();
        const char* last = value.data() + value.size();
        if (!value.empty() && value.find_first_of(".eE") == std::string::npos && std::from_chars(first, last, i).ptr == last) {
          // As BT.CPP: an `int` entry when the value fits, so int ports can read it.
          if (i >= std::numeric_limits<int>::min() && i <= std::numeric_limits<int>::max()) child_bb->set(port, static_cast<int>(i));
          else child_bb->set(port, i);
        } else {
          if (const auto r = std::from_chars(first, last, d); !value.empty() && r.ec == std::errc() && r.ptr == last) v = Value(d);
          child_bb->set(port, v);
        }
      }
      config.ports.push_back(std::move(b));
    }
    child_bb->enableAutoRemapping(autoremap);

    std::string path = tree_.subtrees_[sub_index].instance_name;
    if (!path.empty()) path += "/";
    const char* name_attr = e->Attribute("name");
    path += name_attr ? std::string(name_attr) : fmt::format("{}::{}", id, config.uid);
    for (const auto& s : tree_.subtrees_)
      if (s.instance_name == path)
        fail(doc, e, fmt::format("Duplicate SubTree path detected: '{}'. Multiple SubTree nodes with the same 'name' attribute under the same parent are not allowed.", path));
    config.path = prefix + instance_name + (name_attr ? "" : "::" + std::to_string(config.uid));
    auto sub = makeSubTreeNode(instance_name, std::move(config));
    TreeNode* raw = sub.get();
    tree_.nodes_.push_back(std::move(sub));
    tree_.subtrees_[sub_index].nodes.push_back(raw);
    attach(parent, raw);
    subtree(id, path, child_bb, raw, ancestors, doc, e->GetLineNum());
  }

  BehaviorTreeFactory::Impl& f_;
  Tree& tree_;
  std::vector<const NodeManifest*> kept_;
};

// ---- loading documents -------------------------------------------------------------------------

void BehaviorTreeFactory::Impl::verify(const LoadedDocument& d) {
  const xml::XMLElement* root = d.doc->RootElement();
  int models = 0;
  for (auto* m = root->FirstChildElement("TreeNodesModel"); m; m = m->NextSiblingElement("TreeNodesModel"))
    if (++models > 1) throw TreeError(fmt::format("{}: Only a single node <TreeNodesModel> is supported", where(&d, m->GetLineNum())));
  int trees_here = 0;
  for (auto* t = root->FirstChildElement(); t; t = t->NextSiblingElement()) ++trees_here;
  for (auto* t = root->FirstChildElement("BehaviorTree"); t; t = t->NextSiblingElement("BehaviorTree")) {
    const char* id = t->Attribute("ID");
    if ((!id || !*id) && trees_here > 1) throw TreeError(fmt::format("{}: The tag <BehaviorTree> must have the attribute [ID]", where(&d, t->GetLineNum())));
    if (id && *id)
      if (const std::string bad = modelNameError(id); !bad.empty()) throw TreeError(fmt::format("{}: <BehaviorTree ID=\"{}\">: {}", where(&d, t->GetLineNum()), id, bad));
    if (id && manifests.count(id)) throw TreeError(fmt::format("{}: The attribute [ID] of tag <BehaviorTree> must not use the name of a registered Node", where(&d, t->GetLineNum())));
    int children = 0;
    for (auto* c = t->FirstChildElement(); c; c = c->NextSiblingElement()) ++children;
    if (children != 1) throw TreeError(fmt::format("{}: The tag <BehaviorTree> with ID '{}' must have exactly 1 child", where(&d, t->GetLineNum()), id ? id : ""));
  }
}

void BehaviorTreeFactory::Impl::load(std::unique_ptr<LoadedDocument> d, std::vector<std::filesystem::path>& stack, bool first) {
  const std::string file = d->path.empty() ? "<text>" : d->path.string();
  if (d->doc->Error()) throw TreeError(fmt::format("{}:{}: Error parsing the XML: {}", file, d->doc->ErrorLineNum(), d->doc->ErrorStr()));
  const xml::XMLElement* root = d->doc->RootElement();
  if (!root) throw TreeError(fmt::format("{}: Invalid XML: missing root element", file));
  if (std::string_view(root->Name()) != "root") throw TreeError(fmt::format("{}:{}: The XML must have a root node called <root>", file, root->GetLineNum()));
  const char* format = root->Attribute("BTCPP_format");
  if (!format)
    warnings.push_back(fmt::format("{}:{}: warning: the first tag of the XML (<root>) should contain the attribute [BTCPP_format=\"4\"]; "
                                   "check that the XML is compatible with version 4.x of BT.CPP",
                                   file, root->GetLineNum()));
  else if (std::string_view(format) != "4")
    warnings.push_back(fmt::format("{}:{}: warning: BTCPP_format=\"{}\": this engine reads version 4", file, root->GetLineNum(), format));

  const std::filesystem::path dir = d->path.empty() ? std::filesystem::current_path() : d->path.parent_path();
  for (auto* inc = root->FirstChildElement("include"); inc; inc = inc->NextSiblingElement("include")) {
    const char* p = inc->Attribute("path");
    if (!p) throw TreeError(fmt::format("{}:{}: Invalid <include> tag: missing 'path' attribute", file, inc->GetLineNum()));
    if (inc->Attribute("ros_pkg"))
      throw TreeError(fmt::format("{}:{}: <include ros_pkg=\"{}\">: ROS packages cannot be resolved here; use a path relative to this file", file, inc->GetLineNum(), inc->Attribute("ros_pkg")));
    std::filesystem::path target = p;
    if (target.is_relative()) target = dir / target;
    target = target.lexically_normal();
    std::error_code ec;
    const auto canonical = std::filesystem::weakly_canonical(target, ec);
    if (std::find(stack.begin(), stack.end(), canonical) != stack.end())
      throw TreeError(fmt::format("{}:{}: <include path=\"{}\"> includes a file that is already being included (an include cycle)", file, inc->GetLineNum(), p));
    if (!std::filesystem::exists(target)) throw TreeError(fmt::format("{}:{}: <include path=\"{}\">: cannot open {}", file, inc->GetLineNum(), p, target.string()));
    auto next = std::make_unique<LoadedDocument>();
    next->path = target;
    next->doc = std::make_unique<xml::XMLDocument>();
    const std::string text = readFile(target);
    next->doc->Parse(text.c_str(), text.size());
    stack.push_back(canonical);
    load(std::move(next), stack, false);
    stack.pop_back();
  }

  verify(*d);
  if (auto* models = root->FirstChildElement("TreeNodesModel")) {
    for (auto* m = models->FirstChildElement("SubTree"); m; m = m->NextSiblingElement("SubTree")) {
      const char* id = m->Attribute("ID");
      if (!id) throw TreeError(fmt::format("{}:{}: Missing attribute 'ID' in SubTree element within TreeNodesModel", file, m->GetLineNum()));
      PortsList ports;
      for (auto* p = m->FirstChildElement(); p; p = p->NextSiblingElement()) {
        const char* pn = p->Attribute("name");
        if (!pn) throw TreeError(fmt::format("{}:{}: Missing attribute [name] in port (SubTree model)", file, p->GetLineNum()));
        if (const std::string bad = portNameError(pn); !bad.empty()) throw TreeError(fmt::format("{}:{}: <SubTree ID=\"{}\"> model: {}", file, p->GetLineNum(), id, bad));
        PortInfo info;
        info.name = pn;
        const std::string_view tag = p->Name();
        info.direction = tag == "output_port" ? PortDirection::Output : tag == "inout_port" ? PortDirection::InOut : PortDirection::Input;
        info.type = typeNamed(p->Attribute("type") ? p->Attribute("type") : "");
        if (const char* def = p->Attribute("default")) info.default_value = def, info.has_default = true;
        ports.push_back(std::move(info));
      }
      subtree_models[id] = std::move(ports);
    }
  }
  int here = 0;
  std::string only_tree;
  for (auto* t = root->FirstChildElement("BehaviorTree"); t; t = t->NextSiblingElement("BehaviorTree")) {
    const char* id = t->Attribute("ID");
    const std::string name = id && *id ? std::string(id) : "BehaviorTree_" + std::to_string(unnamed_trees++);
    trees[name] = TreeSource{t, d.get()};
    if (++here == 1) only_tree = name;
  }
  if (first) {
    const char* main = root->Attribute("main_tree_to_execute");
    last_main = main ? std::string(main) : here == 1 ? only_tree : std::string();
  }
  if (first && !have_main) {
    have_main = true;
    if (const char* main = root->Attribute("main_tree_to_execute")) main_tree = main;
    else if (here == 1) main_tree = only_tree;
  }
  documents.push_back(std::move(d));
  if (first) {
    // Documents none of whose trees are registered any more (all redefined by later ones) go.
    std::unordered_set<const LoadedDocument*> used;
    for (const auto& [name, src] : trees) used.insert(src.document);
    documents.erase(std::remove_if(documents.begin(), documents.end(), [&](const auto& doc) { return !used.count(doc.get()); }), documents.end());
  }
}

// ---- the factory's interface ---------------------------------------------------------------------

void registerBuiltin(BehaviorTreeFactory& f, NodeKind kind, const std::string& id, PortsList ports, std::string description,
                     std::function<std::unique_ptr<TreeNode>(const std::string&, NodeConfig)> make) {
  NodeManifest m;
  m.kind = kind;
  m.id = id;
  m.ports = std::move(ports);
  m.description = std::move(description);
  m.builtin = true;
  f.registerBuilder(std::move(m), [id, make = std::move(make)](const std::string& name, NodeConfig config) {
    auto node = make(name, std::move(config));
    node->setRegistrationId(id);
    return node;
  });
}

void idleChild(const TreeNode& node) { throw Error(fmt::format("[{}]: A children should not return IDLE", node.name())); }

std::string entryKeyOf(const TreeNode& node) {
  const PortBinding* b = node.binding("entry");
  if (!b || b->text.empty()) throw Error(fmt::format("Missing port 'entry' in {}", node.name()));
  return b->key.empty() ? b->literal : b->key;
}

BehaviorTreeFactory::BehaviorTreeFactory() : impl_(std::make_unique<Impl>()) {
  registerControlNodes(*this);
  registerDecoratorNodes(*this);
  registerLeafNodes(*this);
  NodeManifest subtree;
  subtree.kind = NodeKind::SubTree;
  subtree.id = "SubTree";
  subtree.builtin = true;
  impl_->manifests.emplace("SubTree", subtree);
}

BehaviorTreeFactory::~BehaviorTreeFactory() = default;

void BehaviorTreeFactory::registerBuilder(NodeManifest manifest, Builder builder) {
  if (manifest.id.empty()) throw Error("a node type needs an ID");
  if (parseNodeKind(manifest.id)) throw Error(fmt::format("'{}' cannot be registered: it is one of the XML's generic tags", manifest.id));
  if (const std::string bad = modelNameError(manifest.id); !bad.empty()) throw Error(fmt::format("'{}' cannot be registered: {}", manifest.id, bad));
  for (const auto& p : manifest.ports)
    if (!isAllowedPortName(p.name)) throw Error(fmt::format("node type '{}': '{}' is not an allowed port name", manifest.id, p.name));
  const std::string id = manifest.id;
  impl_->registered[id] = Impl::Registered{std::make_shared<const NodeManifest>(manifest), std::move(builder)};
  impl_->manifests[id] = std::move(manifest);
}

void BehaviorTreeFactory::registerSimpleAction(const std::string& id, SimpleLeafNode::TickFunction f, PortsList ports) {
  NodeManifest m{NodeKind::Action, id, std::move(ports), {}, false};
  registerBuilder(std::move(m), [f](const std::string& name, NodeConfig c) { return std::make_unique<SimpleLeafNode>(name, std::move(c), NodeKind::Action, f); });
}

void BehaviorTreeFactory::registerSimpleCondition(const std::string& id, SimpleLeafNode::TickFunction f, PortsList ports) {
  NodeManifest m{NodeKind::Condition, id, std::move(ports), {}, false};
  registerBuilder(std::move(m), [f](const std::string& name, NodeConfig c) { return std::make_unique<SimpleLeafNode>(name, std::move(c), NodeKind::Condition, f); });
}

void BehaviorTreeFactory::unregister(const std::string& id) {
  impl_->manifests.erase(id);
  impl_->registered.erase(id);
}

void BehaviorTreeFactory::registerScriptingEnum(const std::string& name, std::int64_t value) { (*impl_->enums)[name] = value; }

std::size_t BehaviorTreeFactory::registerStubsFromModel(const std::string& text, const std::string& source, bool replace) {
  xml::XMLDocument doc;
  if (doc.Parse(text.c_str(), text.size()) != xml::XML_SUCCESS)
    throw TreeError(fmt::format("{}:{}: Error parsing the XML: {}", source, doc.ErrorLineNum(), doc.ErrorStr()));
  const xml::XMLElement* root = doc.RootElement();
  const xml::XMLElement* models = root && std::string_view(root->Name()) == "TreeNodesModel" ? root : root ? root->FirstChildElement("TreeNodesModel") : nullptr;
  if (!models) throw TreeError(fmt::format("{}: no <TreeNodesModel> in the document", source));
  std::size_t added = 0;
  for (auto* m = models->FirstChildElement(); m; m = m->NextSiblingElement()) {
    const auto kind = parseNodeKind(m->Name());
    if (!kind) throw TreeError(fmt::format("{}:{}: <{}> is not a node kind (Action, Condition, Control, Decorator, SubTree)", source, m->GetLineNum(), m->Name()));
    const char* id = m->Attribute("ID");
    if (!id) throw TreeError(fmt::format("{}:{}: The attribute [ID] is mandatory", source, m->GetLineNum()));
    if (*kind == NodeKind::SubTree) continue;
    if (auto existing = impl_->manifests.find(id); existing != impl_->manifests.end() && (existing->second.builtin || !replace)) continue;
    NodeManifest manifest;
    manifest.kind = *kind;
    manifest.id = id;
    for (auto* p = m->FirstChildElement(); p; p = p->NextSiblingElement()) {
      const std::string_view tag = p->Name();
      if (tag != "input_port" && tag != "output_port" && tag != "inout_port") continue;
      const char* pn = p->Attribute("name");
      if (!pn) throw TreeError(fmt::format("{}:{}: a port of '{}' has no name", source, p->GetLineNum(), id));
      PortInfo info;
      info.name = pn;
      info.direction = tag == "output_port" ? PortDirection::Output : tag == "inout_port" ? PortDirection::InOut : PortDirection::Input;
      info.type = typeNamed(p->Attribute("type") ? p->Attribute("type") : "");
      if (const char* def = p->Attribute("default")) info.default_value = def, info.has_default = true;
      if (const char* t = p->GetText()) info.description = t;
      manifest.ports.push_back(std::move(info));
    }
    const NodeKind k = *kind;
    try {
      registerBuilder(std::move(manifest), [k](const std::string& name, NodeConfig c) -> std::unique_ptr<TreeNode> {
        if (k == NodeKind::Control) return makeSequenceNode(name, std::move(c));
        return std::make_unique<StubNode>(name, std::move(c), k);
      });
    } catch (const Error& e) {
      throw TreeError(fmt::format("{}:{}: {}", source, m->GetLineNum(), e.what()));
    }
    ++added;
  }
  return added;
}

std::size_t BehaviorTreeFactory::registerStubsFromModelFile(const std::filesystem::path& path, bool replace) {
  return registerStubsFromModel(readFile(path), path.string(), replace);
}

void BehaviorTreeFactory::registerBehaviorTreeFromFile(const std::filesystem::path& path) {
  auto d = std::make_unique<LoadedDocument>();
  d->path = path.lexically_normal();
  d->doc = std::make_unique<xml::XMLDocument>();
  const std::string text = readFile(path);
  d->doc->Parse(text.c_str(), text.size());
  std::error_code ec;
  std::vector<std::filesystem::path> stack{std::filesystem::weakly_canonical(path, ec)};
  impl_->load(std::move(d), stack, true);
}

void BehaviorTreeFactory::registerBehaviorTreeFromText(const std::string& text) {
  auto d = std::make_unique<LoadedDocument>();
  d->doc = std::make_unique<xml::XMLDocument>();
  d->doc->Parse(text.c_str(), text.size());
  std::vector<std::filesystem::path> stack;
  impl_->load(std::move(d), stack, true);
}

std::vector<std::string> BehaviorTreeFactory::registeredBehaviorTrees() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : impl_->trees) out.push_back(k);
  return out;
}

std::string BehaviorTreeFactory::mainTreeId() const { return impl_->main_tree; }

void BehaviorTreeFactory::clearRegisteredBehaviorTrees() {
  impl_->trees.clear();
  impl_->documents.clear();
  impl_->subtree_models.clear();
  impl_->main_tree.clear();
  impl_->last_main.clear();
  impl_->have_main = false;
  impl_->unnamed_trees = 0;
}

const std::vector<std::string>& BehaviorTreeFactory::warnings() const { return impl_->warnings; }

Tree BehaviorTreeFactory::createTree(const std::string& tree_id, Blackboard::Ptr blackboard) {
  std::string id = tree_id.empty() ? impl_->main_tree : tree_id;
  if (id.empty()) {
    if (impl_->trees.size() == 1) id = impl_->trees.begin()->first;
    else throw TreeError("[main_tree_to_execute] was not specified correctly");
  }
  Tree tree;
  TreeBuilder(*impl_, tree).build(id, blackboard ? std::move(blackboard) : Blackboard::create());
  return tree;
}

Tree BehaviorTreeFactory::createTreeFromText(const std::string& xml_text, Blackboard::Ptr blackboard) {
  // As BT.CPP 4.10: the document joins the trees registered before (its subtrees may be
  // among them), and the tree created is the one it names or its only one.
  registerBehaviorTreeFromText(xml_text);
  return createTree(impl_->lastMainTree("<text>"), std::move(blackboard));
}

Tree BehaviorTreeFactory::createTreeFromFile(const std::filesystem::path& path, Blackboard::Ptr blackboard) {
  registerBehaviorTreeFromFile(path);
  return createTree(impl_->lastMainTree(path.lexically_normal().string()), std::move(blackboard));
}

const std::map<std::string, NodeManifest, std::less<>>& BehaviorTreeFactory::manifests() const { return impl_->manifests; }

namespace {
void addModel(const NodeManifest& m, xml::XMLDocument& doc, xml::XMLElement* parent) {
  xml::XMLElement* e = doc.NewElement(std::string(toString(m.kind)).c_str());
  e->SetAttribute("ID", m.id.c_str());
  for (const auto& p : m.ports) {
    const char* tag = p.direction == PortDirection::Input ? "input_port" : p.direction == PortDirection::Output ? "output_port" : "inout_port";
    xml::XMLElement* pe = doc.NewElement(tag);
    pe->SetAttribute("name", p.name.c_str());
    if (p.type && p.type->strongly_typed) pe->SetAttribute("type", p.type->name.c_str());
    if (p.has_default) pe->SetAttribute("default", p.default_value.c_str());
    if (!p.description.empty()) pe->SetText(p.description.c_str());
    e->InsertEndChild(pe);
  }
  parent->InsertEndChild(e);
}
std::string print(xml::XMLDocument& doc) {
  xml::XMLPrinter printer;
  doc.Print(&printer);
  return std::string(printer.CStr(), static_cast<std::size_t>(printer.CStrSize() - 1));
}
}  // namespace

std::string BehaviorTreeFactory::exportModel(bool include_builtins) const {
  xml::XMLDocument doc;
  xml::XMLElement* root = doc.NewElement("root");
  root->SetAttribute("BTCPP_format", "4");
  doc.InsertFirstChild(root);
  xml::XMLElement* models = doc.NewElement("TreeNodesModel");
  root->InsertEndChild(models);
  for (const auto& [id, m] : impl_->manifests)
    if ((include_builtins || !m.builtin) && m.kind != NodeKind::SubTree) addModel(m, doc, models);
  return print(doc);
}

std::string Tree::toXml(bool add_metadata, bool add_builtin_models) const {
  xml::XMLDocument doc;
  xml::XMLElement* root = doc.NewElement("root");
  root->SetAttribute("BTCPP_format", 4);
  doc.InsertFirstChild(root);
  std::function<void(const TreeNode&, xml::XMLElement*)> add = [&](const TreeNode& n, xml::XMLElement* parent) {
    xml::XMLElement* e = doc.NewElement(n.registrationId().c_str());
    if (n.kind() == NodeKind::SubTree) {
      // the subtree's ID is the tree whose root is this node's child
      std::string id;
      for (const auto& s : subtrees_)
        if (!n.children().empty() && !s.nodes.empty() && s.nodes.front() == n.children().front()) id = s.tree_id;
      e->SetAttribute("ID", id.c_str());
      if (add_metadata) e->SetAttribute("_fullpath", n.fullPath().c_str());
    } else {
      e->SetAttribute("name", n.name().c_str());
    }
    if (add_metadata) e->SetAttribute("_uid", n.uid());
    for (const auto& b : n.config().ports) e->SetAttribute(b.name.c_str(), b.text.c_str());
    if (const auto& c = n.config().conditions) {
      for (std::size_t i = 0; i < c->pre.size(); ++i)
        if (c->pre[i]) e->SetAttribute(NodeConditions::kPreNames[i], c->pre[i]->code().c_str());
      for (std::size_t i = 0; i < c->post.size(); ++i)
        if (c->post[i]) e->SetAttribute(NodeConditions::kPostNames[i], c->post[i]->code().c_str());
    }
    parent->InsertEndChild(e);
    if (n.kind() != NodeKind::SubTree)
      for (const auto* c : n.children()) add(*c, e);
  };
  for (const auto& s : subtrees_) {
    xml::XMLElement* t = doc.NewElement("BehaviorTree");
    t->SetAttribute("ID", s.tree_id.c_str());
    t->SetAttribute("_fullpath", s.instance_name.c_str());
    root->InsertEndChild(t);
    if (!s.nodes.empty()) add(*s.nodes.front(), t);
  }
  xml::XMLElement* models = doc.NewElement("TreeNodesModel");
  root->InsertEndChild(models);
  std::map<std::string, const NodeManifest*> used;
  for (const auto& n : nodes_)
    if (n->config().manifest && (add_builtin_models || !n->config().manifest->builtin)) used.emplace(n->config().manifest->id, n->config().manifest);
  for (const auto& [id, m] : used) addModel(*m, doc, models);
  return print(doc);
}

}  // namespace brigade::bt
