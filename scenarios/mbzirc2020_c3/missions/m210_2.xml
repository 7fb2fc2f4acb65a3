<?xml version="1.0"?>
<!-- The second M210 (water): the tower's south facade, then home and land. -->
<root BTCPP_format="4" main_tree_to_execute="M210SouthMission">
  <include path="common.xml"/>
  <!-- The re-tasking trees: this robot takes fires the station offers it. -->
  <include path="offered.xml"/>
  <BehaviorTree ID="M210SouthMission">
    <Sequence name="m210_2">
      <WaitForStart name="wait_for_clearance"/>
      <TakeOff height="4.0"/>
      <ForceSuccess>
        <SubTree ID="FacadeMission" name="south_facade"
                 facade_path="1,-2.5,3.0 | 9,-2.5,3.0 | 9,-2.5,8.0 | 1,-2.5,8.0 | 1,-2.5,13.0 | 9,-2.5,13.0" standoff="0;-2.5;0" facing="1.5708"/>
      </ForceSuccess>
      <SubTree ID="GotoAndLand" name="home" home="{home}"/>
    </Sequence>
  </BehaviorTree>
</root>
