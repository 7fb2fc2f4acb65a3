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
       wall's, and a fire on the next wall would get the wrong one. At each end the sweep goes
       1 m into the corner turned 20 degrees towards it (at the last, after stepping back): the
       inflation keeps the UAV 2.4 m from the next wall, and facing the wall its camera's 32
       degrees never showed a fire 1.2 m from the corner for the half metre of travel a fire
       needs to be confirmed (default seeds 6, 11 and 18: floor 2's east-wall site). Each leg starts
       where the UAV is: FollowPath holds its heading from the first waypoint on. -->
  <BehaviorTree ID="IndoorWallMission">
    <Sequence name="indoor_wall">
      <Script code="fd_found := false"/>
      <Parallel name="sweep_and_detect" success_count="1" failure_count="1">
        <Sequence name="sweep">
          <FollowPath name="into_first_corner" waypoints="{first_corner}" yaw="{first_corner_facing}" speed="{sweep_speed}" tolerance="0.2"/>
          <FollowPath name="along_wall" waypoints="{sweep_path}" yaw="{facing}" speed="{sweep_speed}" tolerance="0.2"/>
          <FollowPath name="into_last_corner" waypoints="{last_corner}" yaw="{last_corner_facing}" speed="{sweep_speed}" tolerance="0.2"/>
        </Sequence>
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
       both ends, turned towards the corner: a fire in a corner is in view for the few seconds
       and the half metre confirmation takes (seed 3's west-wall fire sat at the sweep's end and
       never was). The sweeps fly base_link in
       the band the 1.2 m inflation leaves between slab and ceiling; fires sit 1 m above the slab. -->
  <BehaviorTree ID="TowerFloor1IndoorMission">
    <Fallback name="tower_floor_1">
      <SubTree ID="IndoorWallMission" name="east_wall" first_corner="7.4,3.4,6.6 | 7.4,2.4,6.6" first_corner_facing="-0.35"
               sweep_path="7.4,2.4,6.6 | 7.4,9.2,6.6" facing="0.0" last_corner="7.4,9.2,6.6 | 7.4,8.2,6.6 | 7.4,9.2,6.6" last_corner_facing="0.35"
               wall="10.4,0.8,6.2 | 10.4,10.4,6.2" standoff="-2.5;0;0.3"/>
      <SubTree ID="IndoorWallMission" name="north_wall" first_corner="8.2,7.4,6.6 | 9.2,7.4,6.6" first_corner_facing="1.22"
               sweep_path="9.2,7.4,6.6 | 1.2,7.4,6.6" facing="1.5708" last_corner="1.2,7.4,6.6 | 2.2,7.4,6.6 | 1.2,7.4,6.6" last_corner_facing="1.92"
               wall="10.4,10.4,6.2 | -0.1,10.4,6.2" standoff="0;-2.5;0.3"/>
      <SubTree ID="IndoorWallMission" name="west_wall" first_corner="3,8.2,6.6 | 3,9.2,6.6" first_corner_facing="2.79"
               sweep_path="3,9.2,6.6 | 3,2,6.6" facing="3.14159" last_corner="3,2,6.6 | 3,3,6.6 | 3,2,6.6" last_corner_facing="-2.79"
               wall="0.0,10.4,6.2 | 0.0,0.8,6.2" standoff="2.5;0;0.3"/>
      <SubTree ID="IndoorWallMission" name="south_wall" first_corner="2.2,3.8,6.6 | 1.2,3.8,6.6" first_corner_facing="-1.92"
               sweep_path="1.2,3.8,6.6 | 9.2,3.8,6.6" facing="-1.5708" last_corner="9.2,3.8,6.6 | 8.2,3.8,6.6 | 9.2,3.8,6.6" last_corner_facing="-1.22"
               wall="-0.1,0.8,6.2 | 10.4,0.8,6.2" standoff="0;2.5;0.3"/>
    </Fallback>
  </BehaviorTree>
  <BehaviorTree ID="TowerFloor2IndoorMission">
    <Fallback name="tower_floor_2">
      <SubTree ID="IndoorWallMission" name="east_wall" first_corner="7.4,3.4,12 | 7.4,2.4,12" first_corner_facing="-0.35"
               sweep_path="7.4,2.4,12 | 7.4,9.2,12" facing="0.0" last_corner="7.4,9.2,12 | 7.4,8.2,12 | 7.4,9.2,12" last_corner_facing="0.35"
               wall="10.4,0.8,11.0 | 10.4,10.4,11.0" standoff="-2.5;0;0.3"/>
      <SubTree ID="IndoorWallMission" name="north_wall" first_corner="8.2,7.4,12 | 9.2,7.4,12" first_corner_facing="1.22"
               sweep_path="9.2,7.4,12 | 1.2,7.4,12" facing="1.5708" last_corner="1.2,7.4,12 | 2.2,7.4,12 | 1.2,7.4,12" last_corner_facing="1.92"
               wall="10.4,10.4,11.0 | -0.1,10.4,11.0" standoff="0;-2.5;0.3"/>
      <SubTree ID="IndoorWallMission" name="west_wall" first_corner="3,8.2,12 | 3,9.2,12" first_corner_facing="2.79"
               sweep_path="3,9.2,12 | 3,2,12" facing="3.14159" last_corner="3,2,12 | 3,3,12 | 3,2,12" last_corner_facing="-2.79"
               wall="0.0,10.4,11.0 | 0.0,0.8,11.0" standoff="2.5;0;0.3"/>
      <SubTree ID="IndoorWallMission" name="south_wall" first_corner="2.2,3.8,12 | 1.2,3.8,12" first_corner_facing="-1.92"
               sweep_path="1.2,3.8,12 | 9.2,3.8,12" facing="-1.5708" last_corner="9.2,3.8,12 | 8.2,3.8,12 | 9.2,3.8,12" last_corner_facing="-1.22"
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
      <input_port name="first_corner">1 m towards the corner the sweep starts at, into it</input_port>
      <input_port name="first_corner_facing">heading meanwhile, 20 degrees towards the corner [rad]</input_port>
      <input_port name="sweep_path">from there along the wall, into the last corner</input_port>
      <input_port name="facing">heading that points the camera and nozzle at the wall [rad]</input_port>
      <input_port name="last_corner">from there 1 m back and into the corner again</input_port>
      <input_port name="last_corner_facing">heading meanwhile, 20 degrees towards that corner [rad]</input_port>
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
