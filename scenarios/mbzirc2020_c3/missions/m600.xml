<?xml version="1.0"?>
<!-- The M600 (blanket and water): take off after a delay, the outdoor fire with the blanket, the
     tower's west ("left") facade with water, then home and land. Each sub-mission is wrapped in
     ForceSuccess so a failed one does not stop the next (paper, Section 6). -->
<root BTCPP_format="4" main_tree_to_execute="M600Mission">
  <include path="common.xml"/>
  <!-- The re-tasking trees: this robot takes fires the station offers it. -->
  <include path="offered.xml"/>
  <BehaviorTree ID="M600Mission">
    <Sequence name="m600">
      <WaitForStart name="wait_for_clearance"/>
      <Wait name="takeoff_delay" seconds="5"/>
      <TakeOff height="4.0"/>
      <ForceSuccess>
        <SubTree ID="FireOutsideMission" name="outdoor_fire"
                 exploration_path="-4,-8,4 | -20,-8,4 | -20,2,4 | -20,12,4 | -8,18,4 | 5,20,4 | 20,12,4 | 22,0,4 | 20,-12,4 | 6,-16,4"/>
      </ForceSuccess>
      <ForceSuccess>
        <SubTree ID="FacadeMission" name="west_facade"
                 facade_path="-3,1,8.0 | -3,10,8.0 | -3,10,13.0 | -3,1,13.0" standoff="-2.5;0;0" facing="0.0"/>
      </ForceSuccess>
      <SubTree ID="GotoAndLand" name="home" home="{home}"/>
    </Sequence>
  </BehaviorTree>
</root>
