<?xml version="1.0"?>
<!-- The default trial's SIAR (the UGV): the ground floor's indoor fire, wherever the rules allow
     it: the annex's west room, its east room, then the tower's ground floor through the annex
     door; at each, 2 m in front of the wall, facing it (the hose's camera sees 32 degrees), until
     one has the fire. -->
<root BTCPP_format="4" main_tree_to_execute="SiarDefaultMission">
  <include path="default_common.xml"/>
  <!-- The re-tasking trees: this robot takes fires the station offers it. -->
  <include path="offered.xml"/>
  <BehaviorTree ID="SiarDefaultMission">
    <Sequence name="siar">
      <WaitForStart name="wait_for_start"/>
      <Sequence name="enter_building">
        <GoToGoal name="before_entrance" waypoint="-7.5;-1.5;0" tolerance="0.4"/>
        <GoToGoal name="through_entrance" waypoint="-7.5;2.0;0" tolerance="0.4"/>
      </Sequence>
      <Fallback name="ground_floor_indoor">
        <SubTree ID="CheckFireFacingAndExtinguish" name="annex_west_room" point="-8.2;3.0;0" facing="3.14159"/>
        <Sequence name="annex_east_room">
          <GoToGoal name="before_inner_door" waypoint="-6.4;4.8;0" tolerance="0.3"/>
          <GoToGoal name="past_inner_door" waypoint="-4.0;4.8;0" tolerance="0.4"/>
          <SubTree ID="CheckFireFacingAndExtinguish" point="-3.0;8.4;0" facing="1.5708"/>
        </Sequence>
        <Sequence name="tower_ground_floor">
          <GoToGoal name="before_tower_door" waypoint="-1.6;4.8;0" tolerance="0.3"/>
          <GoToGoal name="past_tower_door" waypoint="1.4;4.8;0" tolerance="0.4"/>
          <!-- Round the inner wall's south end (5.2, 4.0) with room to spare: the planner's 0.45 m
               margin (SIAR is 0.55 m in radius, for the annex's 1.4 m doors) grazed it. -->
          <GoToGoal name="past_inner_wall" waypoint="5.2;2.4;0" tolerance="0.4"/>
          <SubTree ID="CheckFireFacingAndExtinguish" point="8.4;3.0;0" facing="0.0"/>
        </Sequence>
      </Fallback>
    </Sequence>
  </BehaviorTree>
</root>
