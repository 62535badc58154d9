<!-- A DiscoTech agent: a cylinder on planar root joints, driven by velocity servos in
     its own frame (thrust along its heading, lateral grip, yaw). The collision proxy is
     a sphere of the cylinder's radius: in this planar world (every centre at the same
     height) sphere contacts are exactly the 2-D disc contacts. The margin (set from
     vimaxson_mj.world.mjcf.entities.TOUCH_MARGIN) is the skin within which a contact, and touch,
     begins. -->
<mujoco model="agent">
  <compiler angle="radian"/>
  <default>
    <default class="agent_root">
      <joint damping="0" armature="0" limited="false"/>
    </default>
    <default class="agent_visual">
      <geom type="cylinder" contype="0" conaffinity="0" group="1"/>
    </default>
  </default>
  <worldbody>
    <body name="body" pos="0 0 0.06">
      <joint name="slide_x" class="agent_root" type="slide" axis="1 0 0"/>
      <joint name="slide_y" class="agent_root" type="slide" axis="0 1 0"/>
      <joint name="hinge_z" class="agent_root" type="hinge" axis="0 0 1"/>
      <geom name="collision" type="sphere" size="0.12" contype="4" conaffinity="7" group="3"
            mass="4.5" condim="1" rgba="1 1 1 0.2"/>
      <geom name="shell" class="agent_visual" size="0.12 0.05" rgba="0.25 0.25 0.3 1" mass="0"/>
      <geom name="marker" class="agent_visual" size="0.07 0.052" rgba="1 1 1 1" mass="0"/>
      <geom name="heading" class="agent_visual" type="box" pos="0.085 0 0.055"
            size="0.035 0.018 0.004" rgba="1 0.55 0 1" mass="0"/>
      <site name="drive" pos="0 0 0" size="0.01" group="4"/>
    </body>
  </worldbody>
  <actuator>
    <velocity name="thrust" site="drive" gear="1 0 0 0 0 0" kv="900" ctrllimited="true"
              ctrlrange="-2 2" forcelimited="true" forcerange="-2000 2000"/>
    <velocity name="grip" site="drive" gear="0 1 0 0 0 0" kv="900" ctrllimited="false"
              forcelimited="true" forcerange="-2000 2000"/>
    <velocity name="yaw" joint="hinge_z" kv="8" ctrllimited="true" ctrlrange="-3 3"
              forcelimited="true" forcerange="-20 20"/>
  </actuator>
</mujoco>
