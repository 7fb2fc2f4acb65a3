<?xml version="1.0"?>
<!-- The default trial's M600 (blanket and water): the outdoor fire with the blanket (the path
     flies over each of the six places the rules allow one), then the ground floor's facade fire
     with water (14 points: each of the four walls that may hold one in turn until one has it; the
     tower's north face last, where the floor-1 M210 enters and leaves; the east sweep starts off
     the south-east corner and the north one off the north-west, so the way there does not cut a
     corner: seeds 3 and 7 met slab_1's corner rounding it),
     then home and land. Each sub-mission is wrapped in ForceSuccess so a failed one does not stop
     the next. -->
<root BTCPP_format="4" main_tree_to_execute="M600DefaultMission">
  <include path="default_common.xml"/>
  <!-- The re-tasking trees: this robot takes fires the station offers it. -->
  <include path="offered.xml"/>
  <BehaviorTree ID="M600DefaultMission">
    <Sequence name="m600">
      <WaitForStart name="wait_for_clearance"/>
      <TakeOff height="4.0"/>
      <ForceSuccess>
        <SubTree ID="FireOutsideMission" name="outdoor_fire"
                 exploration_path="-15,-5,4 | -18,10,4 | 2,20,4 | 18,5,4 | 20,-10,4 | 6,-8,4"/>
      </ForceSuccess>
      <ForceSuccess>
        <Fallback name="ground_floor_facade">
          <SubTree ID="FacadeMission" name="tower_south_facade"
                   facade_path="-0.5,-2.0,3.0 | 10.0,-2.0,3.0" standoff="0;-2.5;0" facing="1.5708"/>
          <SubTree ID="FacadeMission" name="tower_east_facade"
                   facade_path="12.6,-2.6,3.0 | 13.1,1.0,3.0 | 13.1,10.0,3.0" standoff="2.5;0;0" facing="3.14159"/>
          <SubTree ID="FacadeMission" name="annex_west_facade"
                   facade_path="-13.0,1.5,2.5 | -13.0,10.0,2.5" standoff="-2.5;0;0.3" facing="0.0"/>
          <SubTree ID="FacadeMission" name="tower_north_facade"
                   facade_path="-3.0,13.1,3.0 | 10.0,13.1,3.0" standoff="0;2.5;0" facing="-1.5708"/>
        </Fallback>
      </ForceSuccess>
      <SubTree ID="GotoAndLand" name="home" home="{home}"/>
    </Sequence>
  </BehaviorTree>
</root>
