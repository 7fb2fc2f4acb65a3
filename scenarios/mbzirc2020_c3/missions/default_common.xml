<?xml version="1.0"?>
<!-- Sub-missions of the default trial's own missions (docs/trial.md): fires drawn from the seed,
     so the robots sweep every place the rules allow one instead of going where the paper's fires
     were. Positions are in the map frame, "x;y;z" in metres; paths are "x,y,z | x,y,z | ...". -->
<root BTCPP_format="4">
  <include path="common.xml"/>

  <!-- Into a room through a window: to the point outside it facing in (planned), then the
       straight line through it, slowly. The planner's inflation, sized for the open field,
       closes a 2 m window; the line (the window's axis: the UAV is pulled onto it before it
       advances) has its clearance checked for the body, which sits 0.6 m above base_link (the
       planners lower obstacles by it), so lines fly the base 0.6 m below the window's middle. -->
  <BehaviorTree ID="EnterThroughWindow">
    <Sequence name="enter_through_window">
      <GoToGoal name="before_window" waypoint="{outside}" yaw="{facing_in}" tolerance="0.3"/>
      <FlyThrough name="through_window" from="{outside}" waypoint="{inside}" yaw="{facing_in}" clearance="0.6" speed="1.0"/>
    </Sequence>
  </BehaviorTree>

  <BehaviorTree ID="LeaveThroughWindow">
    <Sequence name="leave_through_window">
      <GoToGoal name="behind_window" waypoint="{inside}" yaw="{facing_out}" tolerance="0.3"/>
      <FlyThrough name="out_of_window" from="{inside}" waypoint="{outside}" yaw="{facing_out}" clearance="0.6" speed="1.0"/>
    </Sequence>
  </BehaviorTree>

  <!-- Along one wall of a room, facing it, while looking for a fire on it; then 2.5 m in front of
       the fire (and 0.3 m above: the front camera looks 10 degrees down) and water with the
       indoor behaviour. Only a fire within 1 m of the wall's line counts: the standoff is this
       wall's, and a fire on the next wall would get the wrong one. -->
  <BehaviorTree ID="IndoorWallMission">
    <Sequence name="indoor_wall">
      <Script code="fd_found := false"/>
      <Parallel name="sweep_and_detect" success_count="1" failure_count="1">
        <FollowPath waypoints="{sweep_path}" yaw="{facing}" speed="{sweep_speed}" tolerance="0.2"/>
        <FireDetection3D duration="{detection_time}" kind="indoor" near="{wall}" within="1.0" found="{fd_found}" fire_position="{fire}"/>
      </Parallel>
      <CheckBool value="{fd_found}"/>
      <MathOperation name="attack_point_in_front" a="{fire}" b="{standoff}" operator="+" result="{attack_point}"/>
      <GoToGoal waypoint="{attack_point}" yaw="{facing}"/>
      <FireExtinguish variant="uav_indoor_water" fire_position="{fire}"/>
    </Sequence>
  </BehaviorTree>

  <!-- The UGV at one inspection point, facing the wall a fire may be on (its camera sees 32
       degrees): look for an indoor fire and put it out with its hose. -->
  <BehaviorTree ID="CheckFireFacingAndExtinguish">
    <Sequence name="inspect_facing">
      <Script code="fd_found := false"/>
      <GoToGoal waypoint="{point}" yaw="{facing}" tolerance="0.4"/>
      <FireDetection3D duration="{detection_time}" kind="indoor" found="{fd_found}" fire_position="{fire}"/>
      <CheckBool value="{fd_found}"/>
      <FireExtinguish variant="ugv_water" fire_position="{fire}"/>
    </Sequence>
  </BehaviorTree>

  <!-- One floor of the tower (x -0.1..10.5, y 0.7..10.5 inside): each wall in turn from 3 m
       until one has a fire, which the sweep that finds it attacks. Each sweep steps 1 m back at
       both ends: a fire in a corner is in view for the few seconds confirmation takes (seed 3's
       west-wall fire sat at the sweep's end and never was). The sweeps fly base_link in
       the band the 1.2 m inflation leaves between slab and ceiling; fires sit 1 m above the slab. -->
  <BehaviorTree ID="TowerFloor1IndoorMission">
    <Fallback name="tower_floor_1">
      <SubTree ID="IndoorWallMission" name="east_wall" sweep_path="7.4,3,6.6 | 7.4,2,6.6 | 7.4,9.2,6.6 | 7.4,8.2,6.6" facing="0.0"
               wall="10.4,0.8,6.2 | 10.4,10.4,6.2" standoff="-2.5;0;0.3"/>
      <SubTree ID="IndoorWallMission" name="north_wall" sweep_path="8.2,7.4,6.6 | 9.2,7.4,6.6 | 1.2,7.4,6.6 | 2.2,7.4,6.6" facing="1.5708"
               wall="10.4,10.4,6.2 | -0.1,10.4,6.2" standoff="0;-2.5;0.3"/>
      <SubTree ID="IndoorWallMission" name="west_wall" sweep_path="3,8.2,6.6 | 3,9.2,6.6 | 3,2,6.6 | 3,3,6.6" facing="3.14159"
               wall="0.0,10.4,6.2 | 0.0,0.8,6.2" standoff="2.5;0;0.3"/>
      <SubTree ID="IndoorWallMission" name="south_wall" sweep_path="2.2,3.8,6.6 | 1.2,3.8,6.6 | 9.2,3.8,6.6 | 8.2,3.8,6.6" facing="-1.5708"
               wall="-0.1,0.8,6.2 | 10.4,0.8,6.2" standoff="0;2.5;0.3"/>
    </Fallback>
  </BehaviorTree>
  <BehaviorTree ID="TowerFloor2IndoorMission">
    <Fallback name="tower_floor_2">
      <SubTree ID="IndoorWallMission" name="east_wall" sweep_path="7.4,3,12 | 7.4,2,12 | 7.4,9.2,12 | 7.4,8.2,12" facing="0.0"
               wall="10.4,0.8,11.0 | 10.4,10.4,11.0" standoff="-2.5;0;0.3"/>
      <SubTree ID="IndoorWallMission" name="north_wall" sweep_path="8.2,7.4,12 | 9.2,7.4,12 | 1.2,7.4,12 | 2.2,7.4,12" facing="1.5708"
               wall="10.4,10.4,11.0 | -0.1,10.4,11.0" standoff="0;-2.5;0.3"/>
      <SubTree ID="IndoorWallMission" name="west_wall" sweep_path="3,8.2,12 | 3,9.2,12 | 3,2,12 | 3,3,12" facing="3.14159"
               wall="0.0,10.4,11.0 | 0.0,0.8,11.0" standoff="2.5;0;0.3"/>
      <SubTree ID="IndoorWallMission" name="south_wall" sweep_path="2.2,3.8,12 | 1.2,3.8,12 | 9.2,3.8,12 | 8.2,3.8,12" facing="-1.5708"
               wall="-0.1,0.8,11.0 | 10.4,0.8,11.0" standoff="0;2.5;0.3"/>
    </Fallback>
  </BehaviorTree>

  <TreeNodesModel>
    <SubTree ID="EnterThroughWindow">
      <input_port name="outside">in front of the window, outside, "x;y;z"</input_port>
      <input_port name="inside">behind it, in the room, "x;y;z"</input_port>
      <input_port name="facing_in">heading through the window into the room [rad]</input_port>
    </SubTree>
    <SubTree ID="LeaveThroughWindow">
      <input_port name="inside"/>
      <input_port name="outside"/>
      <input_port name="facing_out">heading through the window out of the room [rad]</input_port>
    </SubTree>
    <SubTree ID="IndoorWallMission">
      <input_port name="sweep_path"/>
      <input_port name="facing">heading that points the camera and nozzle at the wall [rad]</input_port>
      <input_port name="wall">the wall's line at the fires' height</input_port>
      <input_port name="standoff">offset from the fire to the attack point, along the wall's normal</input_port>
      <input_port name="detection_time" default="60.0"/>
      <input_port name="sweep_speed" default="0.6"/>
    </SubTree>
    <SubTree ID="CheckFireFacingAndExtinguish">
      <input_port name="point"/>
      <input_port name="facing">heading towards the wall [rad]</input_port>
      <input_port name="detection_time" default="20.0"/>
    </SubTree>
    <SubTree ID="TowerFloor1IndoorMission"/>
    <SubTree ID="TowerFloor2IndoorMission"/>
  </TreeNodesModel>
</root>
