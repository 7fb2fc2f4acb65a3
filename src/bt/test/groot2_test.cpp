// The Groot2 publisher answers BT.CPP's protocol: a client in the role of Groot2 asks for the
// tree, the statuses and a blackboard.
#include <gtest/gtest.h>

#include <cstring>

#include <nlohmann/json.hpp>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "brigade/bt/groot2_publisher.hpp"
#include "bt_test_nodes.hpp"

namespace brigade::bt {
namespace {

zmq::multipart_t ask(zmq::socket_t& s, char type, const std::string& extra = {}) {
  std::string header(6, '\0');
  header[0] = 2;
  header[1] = type;
  const std::uint32_t id = 0x01020304;
  std::memcpy(header.data() + 2, &id, 4);
  zmq::multipart_t req;
  req.addstr(header);
  if (!extra.empty()) req.addstr(extra);
  req.send(s);
  zmq::multipart_t rep;
  rep.recv(s);
  return rep;
}

TEST(Groot2Publisher, AnswersTreeStatusAndBlackboard) {
  BehaviorTreeFactory f;
  auto leaves = testing::registerTestLeaves(f);
  (*leaves)["a"].running_ticks = 10;
  Tree tree = f.createTreeFromText(testing::wrap(R"(<Sequence><Script code="speed := 2.5"/><Leaf id="a"/></Sequence>)"));
  const unsigned port = 21667;
  Groot2Publisher pub(tree, port);
  tree.tickOnce();
  pub.snapshotBlackboards();

  zmq::context_t ctx;
  zmq::socket_t client(ctx, zmq::socket_type::req);
  client.set(zmq::sockopt::rcvtimeo, 5000);
  client.connect("tcp://127.0.0.1:" + std::to_string(port));

  auto full = ask(client, 'T');
  ASSERT_EQ(full.size(), 2u);
  EXPECT_EQ(full[0].size(), 22u);  // request header + 16-byte tree id
  EXPECT_EQ(full[0].data<char>()[1], 'T');
  EXPECT_NE(full[1].to_string().find(R"(_uid="3")"), std::string::npos);

  auto status = ask(client, 'S');
  const std::string s = status[1].to_string();
  ASSERT_EQ(s.size(), 9u);  // 3 nodes x (uid, status)
  std::uint16_t uid = 0;
  std::memcpy(&uid, s.data() + 6, 2);
  EXPECT_EQ(uid, 3);
  EXPECT_EQ(static_cast<NodeStatus>(s[8]), NodeStatus::Running);
  EXPECT_EQ(static_cast<NodeStatus>(s[2]), NodeStatus::Running);

  auto bb = ask(client, 'B', "Main");
  const std::string payload = bb[1].to_string();
  const auto j = nlohmann::json::from_msgpack(std::vector<std::uint8_t>(payload.begin(), payload.end()));
  EXPECT_DOUBLE_EQ(j["Main"]["speed"].get<double>(), 2.5);

  auto hook = ask(client, 'I', "{}");
  EXPECT_EQ(hook[0].to_string(), "error");
}

}  // namespace
}  // namespace brigade::bt
