<!-- Textures and materials shared by every DiscoTech scene. -->
<mujoco>
  <asset>
    <texture name="floor_grid" type="2d" builtin="checker" rgb1="0.93 0.93 0.90"
             rgb2="0.88 0.88 0.85" width="256" height="256" mark="edge"
             markrgb="0.80 0.80 0.78"/>
    <material name="floor" texture="floor_grid" texrepeat="8 8" reflectance="0"/>
    <material name="boundary" rgba="0.35 0.35 0.40 1" reflectance="0"/>
  </asset>
</mujoco>
