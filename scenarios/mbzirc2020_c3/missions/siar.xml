<?xml version="1.0"?>
<!-- SIAR (the UGV): enter the building through the annex entrance (centred on its 1.6 m opening),
     then inspect two points with CheckFireAndExtinguish, each 2 m in front of a wall where the
     rules allow a ground-floor fire; the second runs whatever the first found. -->
<root BTCPP_format="4" main_tree_to_execute="SiarMission">
  <include path="common.xml"/>
  <!-- The re-tasking trees: this robot takes fires the station offers it. -->
  <include path="offered.xml"/>
  <BehaviorTree ID="SiarMission">
    <Sequence name="siar">
      <WaitForStart name="wait_for_start"/>
      <Sequence name="enter_building">
        <GoToGoal name="before_entrance" waypoint="-7.5;-1.5;0" tolerance="0.4"/>
        <GoToGoal name="through_entrance" waypoint="-7.5;2.0;0" tolerance="0.4"/>
      </Sequence>
      <ForceSuccess>
        <SubTree ID="CheckFireAndExtinguish" name="west_room" point="-8.0;3.5;0"/>
      </ForceSuccess>
      <Sequence name="through_inner_door">
        <GoToGoal name="before_inner_door" waypoint="-6.4;4.8;0" tolerance="0.3"/>
        <GoToGoal name="past_inner_door" waypoint="-4.0;4.8;0" tolerance="0.4"/>
      </Sequence>
      <ForceSuccess>
        <SubTree ID="CheckFireAndExtinguish" name="east_room" point="-3.0;8.4;0"/>
      </ForceSuccess>
    </Sequence>
  </BehaviorTree>
</root>
