<?xml version="1.0"?>
<!-- The M600 in the Grand Challenge: no blanket fires, so the paper's mission without its outdoor
     part: the annex's west facade (ground floor) with water, then home and land. -->
<root BTCPP_format="4" main_tree_to_execute="M600GrandMission">
  <include path="common.xml"/>
  <BehaviorTree ID="M600GrandMission">
    <Sequence name="m600">
      <WaitForStart name="wait_for_clearance"/>
      <TakeOff height="4.0"/>
      <ForceSuccess>
        <SubTree ID="FacadeMission" name="annex_west_facade"
                 facade_path="-13.0,2,2.5 | -13.0,13,2.5 | -13.0,13,5.0 | -13.0,2,5.0" standoff="-2.5;0;0" facing="0.0"/>
      </ForceSuccess>
      <SubTree ID="GotoAndLand" name="home" home="{home}"/>
    </Sequence>
  </BehaviorTree>
</root>
