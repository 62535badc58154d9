<!-- Visual settings shared by every DiscoTech scene: fast on software GL. -->
<mujoco>
  <visual>
    <global offwidth="1280" offheight="1280" fovy="45"/>
    <quality shadowsize="0" offsamples="0"/>
    <headlight ambient="0.6 0.6 0.6" diffuse="0.5 0.5 0.5" specular="0 0 0"/>
    <map znear="0.01"/>
  </visual>
</mujoco>
