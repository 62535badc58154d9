<!-- The DiscoTech arena: a floor, four boundary walls, lights and cameras.
     Sizes here are placeholders; vimaxson_mj.world.mjcf.entities.Arena resizes them from the layout.
     Collision bits (contype/conaffinity): walls 2/0, reach walls 0/5 (agents and resting
     discs), agents 4/7, resting discs 1/15; a held disc is lifted to 8/1 (see
     vimaxson_mj.world): it meets resting discs only. The reach walls stand a disc's width
     inside the boundary: agents and resting discs stay inside them, so what an agent
     carries never crosses the boundary and every resting disc can be reached. -->
<mujoco model="discotech">
  <include file="common/visual.xml"/>
  <include file="common/materials.xml"/>
  <compiler angle="radian"/>
  <option timestep="0.005" integrator="implicitfast" gravity="0 0 0">
    <flag gravity="disable"/>
  </option>
  <default>
    <default class="boundary">
      <geom type="box" material="boundary" contype="2" conaffinity="0" condim="1"/>
    </default>
    <default class="reach">
      <geom type="box" contype="0" conaffinity="5" condim="1" group="3" rgba="1 1 1 0"/>
    </default>
  </default>
  <worldbody>
    <light name="sun" pos="0 0 6" dir="0 0 -1" directional="true" castshadow="false"
           diffuse="0.4 0.4 0.4"/>
    <geom name="floor" type="plane" size="2 2 0.1" material="floor" contype="0" conaffinity="0"/>
    <geom name="wall_north" class="boundary" pos="0 2.05 0.06" size="2.1 0.05 0.06"/>
    <geom name="wall_south" class="boundary" pos="0 -2.05 0.06" size="2.1 0.05 0.06"/>
    <geom name="wall_east" class="boundary" pos="2.05 0 0.06" size="0.05 2.1 0.06"/>
    <geom name="wall_west" class="boundary" pos="-2.05 0 0.06" size="0.05 2.1 0.06"/>
    <geom name="reach_north" class="reach" pos="0 1.89 0.06" size="2.1 0.05 0.06"/>
    <geom name="reach_south" class="reach" pos="0 -1.89 0.06" size="2.1 0.05 0.06"/>
    <geom name="reach_east" class="reach" pos="1.89 0 0.06" size="0.05 2.1 0.06"/>
    <geom name="reach_west" class="reach" pos="-1.89 0 0.06" size="0.05 2.1 0.06"/>
    <camera name="top_down" pos="0 0 5.5" xyaxes="1 0 0 0 1 0" fovy="45"/>
    <camera name="perspective" pos="0 -4.5 4.0" xyaxes="1 0 0 0 0.66 0.75" fovy="50"/>
  </worldbody>
</mujoco>
