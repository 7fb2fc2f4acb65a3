<?xml version="1.0"?>
<!-- Sub-missions shared by the robots of the MBZIRC 2020 Challenge 3 team (paper, Section 6).
     Positions are in the map frame, "x;y;z" in metres; paths are "x,y,z | x,y,z | ...". -->
<root BTCPP_format="4">
  <!-- Fly an exploration path while looking for a fire; put it out with the blanket from 3 m
       above it. -->
  <BehaviorTree ID="FireOutsideMission">
    <Sequence name="fire_outside">
      <Script code="fd_found := false"/>
      <Parallel name="explore_and_detect" success_count="1" failure_count="1">
        <FollowPath waypoints="{exploration_path}"/>
        <FireDetection3D duration="{detection_time}" kind="outdoor" found="{fd_found}" fire_position="{fire}"/>
      </Parallel>
      <CheckBool value="{fd_found}"/>
      <MathOperation name="attack_point_above" a="{fire}" b="0;0;3" operator="+" result="{attack_point}"/>
      <GoToGoal waypoint="{attack_point}"/>
      <FireExtinguish variant="uav_blanket" fire_position="{fire}"/>
    </Sequence>
  </BehaviorTree>

  <!-- Fly along a facade while looking for its fire; hover 2.5 m in front of it and spray. The
       sweep's rows fly 0.5 m above each floor's fire height: the front camera looks 10 degrees
       down, so at the row's own height a fire 2.9 m away sits at the image's top edge. -->
  <BehaviorTree ID="FacadeMission">
    <Sequence name="facade">
      <Script code="fd_found := false"/>
      <Parallel name="sweep_and_detect" success_count="1" failure_count="1">
        <FollowPath waypoints="{facade_path}" yaw="{facing}" speed="{sweep_speed}"/>
        <FireDetection3D duration="{detection_time}" kind="facade" near="{facade_path}" within="4.0" found="{fd_found}" fire_position="{fire}"/>
      </Parallel>
      <CheckBool value="{fd_found}"/>
      <MathOperation name="attack_point_in_front" a="{fire}" b="{standoff}" operator="+" result="{attack_point}"/>
      <GoToGoal waypoint="{attack_point}" yaw="{facing}"/>
      <FireExtinguish variant="uav_facade_water" fire_position="{fire}"/>
    </Sequence>
  </BehaviorTree>

  <BehaviorTree ID="GotoAndLand">
    <Sequence name="go_home_and_land">
      <GoToGoal waypoint="{home}" tolerance="0.5"/>
      <Land/>
    </Sequence>
  </BehaviorTree>

  <!-- The UGV at one inspection point: look for an indoor fire and put it out with its hose. -->
  <BehaviorTree ID="CheckFireAndExtinguish">
    <Sequence name="inspect">
      <Script code="fd_found := false"/>
      <GoToGoal waypoint="{point}" tolerance="0.4"/>
      <FireDetection3D duration="{detection_time}" kind="indoor" found="{fd_found}" fire_position="{fire}"/>
      <CheckBool value="{fd_found}"/>
      <FireExtinguish variant="ugv_water" fire_position="{fire}"/>
    </Sequence>
  </BehaviorTree>

  <TreeNodesModel>
    <SubTree ID="FireOutsideMission">
      <input_port name="exploration_path"/>
      <input_port name="detection_time" default="300.0"/>
    </SubTree>
    <SubTree ID="FacadeMission">
      <input_port name="facade_path"/>
      <input_port name="standoff">offset from the fire to the attack point, along the facade normal</input_port>
      <input_port name="facing">heading that points the nozzle at the facade [rad]</input_port>
      <input_port name="detection_time" default="240.0"/>
      <input_port name="sweep_speed" default="0.6">speed along the facade [m/s]: the fire stays in view for the detection to confirm it</input_port>
    </SubTree>
    <SubTree ID="GotoAndLand">
      <input_port name="home"/>
    </SubTree>
    <SubTree ID="CheckFireAndExtinguish">
      <input_port name="point"/>
      <input_port name="detection_time" default="20.0"/>
    </SubTree>
  </TreeNodesModel>
</root>
