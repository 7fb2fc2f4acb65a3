<?xml version="1.0"?>
<!-- Re-tasking (docs/trial.md): the trees a robot runs when the station awards it a fire that
     another robot reported and will not attack. The robot's FireOfferResponder bids with these
     fixed IDs and the station's award passes back what it computed: "fire" (the fire, "x;y;z"),
     "attack_point" (from its own planner's bid, "x;y;z") and "facing" (rad). The robot's own
     mission is suspended meanwhile and resumes when this tree ends. -->
<root BTCPP_format="4">
  <!-- A UAV: to the point in front of the facade, facing it, and spray. -->
  <BehaviorTree ID="OfferedFacadeFire">
    <Sequence name="offered_facade_fire">
      <GoToGoal waypoint="{attack_point}" yaw="{facing}"/>
      <FireExtinguish variant="uav_facade_water" fire_position="{fire}"/>
    </Sequence>
  </BehaviorTree>

  <!-- A UAV with a blanket: 3 m above the fire, then the blanket. -->
  <BehaviorTree ID="OfferedOutdoorFire">
    <Sequence name="offered_outdoor_fire">
      <GoToGoal waypoint="{attack_point}"/>
      <FireExtinguish variant="uav_blanket" fire_position="{fire}"/>
    </Sequence>
  </BehaviorTree>

  <!-- The UGV: drive near the indoor fire on its floor and use the hose. -->
  <BehaviorTree ID="OfferedIndoorFireUgv">
    <Sequence name="offered_indoor_fire">
      <GoToGoal waypoint="{attack_point}" yaw="{facing}" tolerance="0.4"/>
      <FireExtinguish variant="ugv_water" fire_position="{fire}"/>
    </Sequence>
  </BehaviorTree>

  <TreeNodesModel>
    <SubTree ID="OfferedFacadeFire">
      <input_port name="fire">the offered fire, "x;y;z"</input_port>
      <input_port name="attack_point">from the robot's bid, "x;y;z"</input_port>
      <input_port name="facing">heading that points the nozzle at the facade [rad]</input_port>
    </SubTree>
    <SubTree ID="OfferedOutdoorFire">
      <input_port name="fire">the offered fire, "x;y;z"</input_port>
      <input_port name="attack_point">from the robot's bid, "x;y;z"</input_port>
    </SubTree>
    <SubTree ID="OfferedIndoorFireUgv">
      <input_port name="fire">the offered fire, "x;y;z"</input_port>
      <input_port name="attack_point">from the robot's bid, "x;y;z"</input_port>
      <input_port name="facing">heading towards the fire [rad]</input_port>
    </SubTree>
  </TreeNodesModel>
</root>
