<plugin file="romulo" rate="10" yaw="face">
      <path depth="2"><circle center="1 0" radius="666666666666666666666666666666666666666666666666666666666666666666666666666666" start_angle="0" direction="cw"/></path>
      <speed u="0.444444444444444444444444444444444444444444440"/>
   "</plugin>