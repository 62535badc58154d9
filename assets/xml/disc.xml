<!-- A DiscoTech disc. Movable discs keep the planar joints (slide x, slide y, hinge z)
     with viscous damping standing in for floor friction; fixed discs (markers) lose them.
     The collision proxy is a sphere of the disc's radius (see agent.xml). -->
<mujoco model="disc">
  <compiler angle="radian"/>
  <default>
    <default class="disc_joint">
      <!-- solimpfriction/solreffriction: a stiff dry friction (frictionloss, set from
           PhysicsParams.floor_friction), so a resting disc pushed below it does not creep. -->
      <joint damping="600" armature="0.001" limited="false" solimpfriction="0.999 0.9999 0.001"
             solreffriction="0.01 1"/>
    </default>
  </default>
  <worldbody>
    <body name="body" pos="0 0 0.06">
      <joint name="slide_x" class="disc_joint" type="slide" axis="1 0 0"/>
      <joint name="slide_y" class="disc_joint" type="slide" axis="0 1 0"/>
      <joint name="hinge_z" class="disc_joint" type="hinge" axis="0 0 1" damping="0.01"/>
      <geom name="collision" type="sphere" size="0.08" contype="1" conaffinity="15" group="3"
            mass="0.5" condim="1" rgba="1 1 1 0.2"/>
      <geom name="visual" type="cylinder" size="0.08 0.04" contype="0" conaffinity="0"
            group="1" rgba="0.85 0.15 0.12 1" mass="0"/>
    </body>
  </worldbody>
</mujoco>
