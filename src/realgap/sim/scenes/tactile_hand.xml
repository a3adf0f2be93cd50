<mujoco model="tactile_hand">
  <compiler angle="radian"/>

  <option timestep="0.001" integrator="implicitfast" cone="elliptic">
    <flag filterparent="disable"/>
  </option>

  <default>
    <joint armature="0.001" damping="0.05"/>
    <default class="link">
      <geom size="0.006 0 0" type="capsule" contype="8" conaffinity="0" mass="0.02"/>
    </default>
    <default class="index_main">
      <joint armature="0" damping="0"/>
      <default class="index_taxel">
        <geom type="box" contype="2" friction="0.5"/>
      </default>
      <default class="index_base">
        <geom type="box" conaffinity="0"/>
      </default>
      <default class="index_indenter">
        <geom conaffinity="2" solref="0.0005" mass="0.01"/>
      </default>
    </default>
    <default class="thumb_main">
      <joint armature="0" damping="0"/>
      <default class="thumb_taxel">
        <geom type="box" contype="2" friction="0.5"/>
      </default>
      <default class="thumb_base">
        <geom type="box" conaffinity="0"/>
      </default>
      <default class="thumb_indenter">
        <geom conaffinity="2" solref="0.0005" mass="0.01"/>
      </default>
    </default>
  </default>

  <worldbody>
    <geom name="table" size="0.3 0.3 0.01" pos="0 0 -0.01" type="box" contype="0" conaffinity="4"/>
    <body name="object" pos="0 0 0.03">
      <joint name="object" type="free" armature="0" damping="0"/>
      <geom name="object" size="0.02 0.02 0.03" type="box" contype="5" conaffinity="10" condim="4" friction="0.8 0.01 0.001" solref="0.005" mass="0.08"/>
      <site name="object" size="0.002"/>
    </body>
    <body name="hand" pos="0 0 0.122" gravcomp="1">
      <joint name="hand_x" type="slide" damping="5" axis="1 0 0"/>
      <joint name="hand_y" type="slide" damping="5" axis="0 1 0"/>
      <joint name="hand_z" type="slide" damping="5"/>
      <geom name="palm" size="0.045 0.015 0.008" type="box" contype="0" conaffinity="0" mass="0.3"/>
      <site name="hand" size="0.002"/>
      <body name="index_root" pos="0.035 0 -0.01" gravcomp="1">
        <joint name="index_j0" range="-0.3 0.3" axis="1 0 0"/>
        <joint name="index_j1" range="-0.4 1.2" axis="0 1 0"/>
        <geom class="link" size="0.006 0.02" pos="0 0 -0.02"/>
        <body name="index_mid" pos="0 0 -0.04" gravcomp="1">
          <joint name="index_j2" range="-0.2 1.3" axis="0 1 0"/>
          <geom class="link" size="0.006 0.015" pos="0 0 -0.015"/>
          <body name="index_tip" pos="0 0 -0.03" gravcomp="1">
            <joint name="index_j3" range="-0.2 1.3" axis="0 1 0"/>
            <geom class="link" size="0.006 0.01" pos="0 0 -0.01"/>
            <site name="index_tip" size="0.002" pos="-0.006 0 -0.012"/>
            <frame pos="-0.0075 0 -0.012" quat="0 -0.707107 0 0.707107">
              <body name="index_pad" gravcomp="1">
                <frame pos="-0.0119037 -0.00625 -0.00587297" quat="0.896791 0 -0.442454 0">
                  <geom name="index_base0" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.0119037 -0.00375 -0.00587297" quat="0.896791 0 -0.442454 0">
                  <geom name="index_base1" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.0119037 -0.00125 -0.00587297" quat="0.896791 0 -0.442454 0">
                  <geom name="index_base2" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.0119037 0.00125 -0.00587297" quat="0.896791 0 -0.442454 0">
                  <geom name="index_base3" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.0119037 0.00375 -0.00587297" quat="0.896791 0 -0.442454 0">
                  <geom name="index_base4" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.0119037 0.00625 -0.00587297" quat="0.896791 0 -0.442454 0">
                  <geom name="index_base5" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.0102246 -0.00625 -0.00402467" quat="0.930508 0 -0.366273 0">
                  <geom name="index_base6" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.0102246 -0.00375 -0.00402467" quat="0.930508 0 -0.366273 0">
                  <geom name="index_base7" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.0102246 -0.00125 -0.00402467" quat="0.930508 0 -0.366273 0">
                  <geom name="index_base8" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.0102246 0.00125 -0.00402467" quat="0.930508 0 -0.366273 0">
                  <geom name="index_base9" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.0102246 0.00375 -0.00402467" quat="0.930508 0 -0.366273 0">
                  <geom name="index_base10" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.0102246 0.00625 -0.00402467" quat="0.930508 0 -0.366273 0">
                  <geom name="index_base11" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00826214 -0.00625 -0.00248053" quat="0.957766 0 -0.287549 0">
                  <geom name="index_base12" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00826214 -0.00375 -0.00248053" quat="0.957766 0 -0.287549 0">
                  <geom name="index_base13" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00826214 -0.00125 -0.00248053" quat="0.957766 0 -0.287549 0">
                  <geom name="index_base14" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00826214 0.00125 -0.00248053" quat="0.957766 0 -0.287549 0">
                  <geom name="index_base15" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00826214 0.00375 -0.00248053" quat="0.957766 0 -0.287549 0">
                  <geom name="index_base16" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00826214 0.00625 -0.00248053" quat="0.957766 0 -0.287549 0">
                  <geom name="index_base17" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00607072 -0.00625 -0.00128335" quat="0.978377 0 -0.20683 0">
                  <geom name="index_base18" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00607072 -0.00375 -0.00128335" quat="0.978377 0 -0.20683 0">
                  <geom name="index_base19" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00607072 -0.00125 -0.00128335" quat="0.978377 0 -0.20683 0">
                  <geom name="index_base20" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00607072 0.00125 -0.00128335" quat="0.978377 0 -0.20683 0">
                  <geom name="index_base21" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00607072 0.00375 -0.00128335" quat="0.978377 0 -0.20683 0">
                  <geom name="index_base22" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00607072 0.00625 -0.00128335" quat="0.978377 0 -0.20683 0">
                  <geom name="index_base23" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00371106 -0.00625 -0.000466314" quat="0.992198 0 -0.124675 0">
                  <geom name="index_base24" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00371106 -0.00375 -0.000466314" quat="0.992198 0 -0.124675 0">
                  <geom name="index_base25" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00371106 -0.00125 -0.000466314" quat="0.992198 0 -0.124675 0">
                  <geom name="index_base26" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00371106 0.00125 -0.000466314" quat="0.992198 0 -0.124675 0">
                  <geom name="index_base27" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00371106 0.00375 -0.000466314" quat="0.992198 0 -0.124675 0">
                  <geom name="index_base28" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00371106 0.00625 -0.000466314" quat="0.992198 0 -0.124675 0">
                  <geom name="index_base29" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00124855 -0.00625 -5.20532e-05" quat="0.999132 0 -0.0416546 0">
                  <geom name="index_base30" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00124855 -0.00375 -5.20532e-05" quat="0.999132 0 -0.0416546 0">
                  <geom name="index_base31" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00124855 -0.00125 -5.20532e-05" quat="0.999132 0 -0.0416546 0">
                  <geom name="index_base32" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00124855 0.00125 -5.20532e-05" quat="0.999132 0 -0.0416546 0">
                  <geom name="index_base33" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00124855 0.00375 -5.20532e-05" quat="0.999132 0 -0.0416546 0">
                  <geom name="index_base34" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00124855 0.00625 -5.20532e-05" quat="0.999132 0 -0.0416546 0">
                  <geom name="index_base35" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00124855 -0.00625 -5.20532e-05" quat="0.999132 0 0.0416546 0">
                  <geom name="index_base36" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00124855 -0.00375 -5.20532e-05" quat="0.999132 0 0.0416546 0">
                  <geom name="index_base37" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00124855 -0.00125 -5.20532e-05" quat="0.999132 0 0.0416546 0">
                  <geom name="index_base38" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00124855 0.00125 -5.20532e-05" quat="0.999132 0 0.0416546 0">
                  <geom name="index_base39" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00124855 0.00375 -5.20532e-05" quat="0.999132 0 0.0416546 0">
                  <geom name="index_base40" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00124855 0.00625 -5.20532e-05" quat="0.999132 0 0.0416546 0">
                  <geom name="index_base41" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00371106 -0.00625 -0.000466314" quat="0.992198 0 0.124675 0">
                  <geom name="index_base42" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00371106 -0.00375 -0.000466314" quat="0.992198 0 0.124675 0">
                  <geom name="index_base43" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00371106 -0.00125 -0.000466314" quat="0.992198 0 0.124675 0">
                  <geom name="index_base44" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00371106 0.00125 -0.000466314" quat="0.992198 0 0.124675 0">
                  <geom name="index_base45" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00371106 0.00375 -0.000466314" quat="0.992198 0 0.124675 0">
                  <geom name="index_base46" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00371106 0.00625 -0.000466314" quat="0.992198 0 0.124675 0">
                  <geom name="index_base47" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00607072 -0.00625 -0.00128335" quat="0.978377 0 0.20683 0">
                  <geom name="index_base48" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00607072 -0.00375 -0.00128335" quat="0.978377 0 0.20683 0">
                  <geom name="index_base49" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00607072 -0.00125 -0.00128335" quat="0.978377 0 0.20683 0">
                  <geom name="index_base50" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00607072 0.00125 -0.00128335" quat="0.978377 0 0.20683 0">
                  <geom name="index_base51" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00607072 0.00375 -0.00128335" quat="0.978377 0 0.20683 0">
                  <geom name="index_base52" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00607072 0.00625 -0.00128335" quat="0.978377 0 0.20683 0">
                  <geom name="index_base53" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00826214 -0.00625 -0.00248053" quat="0.957766 0 0.287549 0">
                  <geom name="index_base54" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00826214 -0.00375 -0.00248053" quat="0.957766 0 0.287549 0">
                  <geom name="index_base55" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00826214 -0.00125 -0.00248053" quat="0.957766 0 0.287549 0">
                  <geom name="index_base56" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00826214 0.00125 -0.00248053" quat="0.957766 0 0.287549 0">
                  <geom name="index_base57" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00826214 0.00375 -0.00248053" quat="0.957766 0 0.287549 0">
                  <geom name="index_base58" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00826214 0.00625 -0.00248053" quat="0.957766 0 0.287549 0">
                  <geom name="index_base59" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.0102246 -0.00625 -0.00402467" quat="0.930508 0 0.366273 0">
                  <geom name="index_base60" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.0102246 -0.00375 -0.00402467" quat="0.930508 0 0.366273 0">
                  <geom name="index_base61" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.0102246 -0.00125 -0.00402467" quat="0.930508 0 0.366273 0">
                  <geom name="index_base62" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.0102246 0.00125 -0.00402467" quat="0.930508 0 0.366273 0">
                  <geom name="index_base63" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.0102246 0.00375 -0.00402467" quat="0.930508 0 0.366273 0">
                  <geom name="index_base64" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.0102246 0.00625 -0.00402467" quat="0.930508 0 0.366273 0">
                  <geom name="index_base65" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.0119037 -0.00625 -0.00587297" quat="0.896791 0 0.442454 0">
                  <geom name="index_base66" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.0119037 -0.00375 -0.00587297" quat="0.896791 0 0.442454 0">
                  <geom name="index_base67" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.0119037 -0.00125 -0.00587297" quat="0.896791 0 0.442454 0">
                  <geom name="index_base68" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.0119037 0.00125 -0.00587297" quat="0.896791 0 0.442454 0">
                  <geom name="index_base69" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.0119037 0.00375 -0.00587297" quat="0.896791 0 0.442454 0">
                  <geom name="index_base70" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.0119037 0.00625 -0.00587297" quat="0.896791 0 0.442454 0">
                  <geom name="index_base71" class="index_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.0119037 -0.00625 -0.00587297" quat="0.896791 0 -0.442454 0">
                  <body name="index_taxel0" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide0" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel0" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch0" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.0119037 -0.00375 -0.00587297" quat="0.896791 0 -0.442454 0">
                  <body name="index_taxel1" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide1" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel1" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch1" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.0119037 -0.00125 -0.00587297" quat="0.896791 0 -0.442454 0">
                  <body name="index_taxel2" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide2" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel2" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch2" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.0119037 0.00125 -0.00587297" quat="0.896791 0 -0.442454 0">
                  <body name="index_taxel3" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide3" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel3" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch3" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.0119037 0.00375 -0.00587297" quat="0.896791 0 -0.442454 0">
                  <body name="index_taxel4" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide4" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel4" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch4" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.0119037 0.00625 -0.00587297" quat="0.896791 0 -0.442454 0">
                  <body name="index_taxel5" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide5" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel5" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch5" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.0102246 -0.00625 -0.00402467" quat="0.930508 0 -0.366273 0">
                  <body name="index_taxel6" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide6" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel6" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch6" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.0102246 -0.00375 -0.00402467" quat="0.930508 0 -0.366273 0">
                  <body name="index_taxel7" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide7" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel7" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch7" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.0102246 -0.00125 -0.00402467" quat="0.930508 0 -0.366273 0">
                  <body name="index_taxel8" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide8" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel8" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch8" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.0102246 0.00125 -0.00402467" quat="0.930508 0 -0.366273 0">
                  <body name="index_taxel9" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide9" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel9" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch9" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.0102246 0.00375 -0.00402467" quat="0.930508 0 -0.366273 0">
                  <body name="index_taxel10" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide10" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel10" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch10" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.0102246 0.00625 -0.00402467" quat="0.930508 0 -0.366273 0">
                  <body name="index_taxel11" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide11" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel11" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch11" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00826214 -0.00625 -0.00248053" quat="0.957766 0 -0.287549 0">
                  <body name="index_taxel12" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide12" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel12" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch12" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00826214 -0.00375 -0.00248053" quat="0.957766 0 -0.287549 0">
                  <body name="index_taxel13" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide13" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel13" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch13" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00826214 -0.00125 -0.00248053" quat="0.957766 0 -0.287549 0">
                  <body name="index_taxel14" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide14" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel14" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch14" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00826214 0.00125 -0.00248053" quat="0.957766 0 -0.287549 0">
                  <body name="index_taxel15" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide15" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel15" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch15" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00826214 0.00375 -0.00248053" quat="0.957766 0 -0.287549 0">
                  <body name="index_taxel16" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide16" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel16" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch16" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00826214 0.00625 -0.00248053" quat="0.957766 0 -0.287549 0">
                  <body name="index_taxel17" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide17" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel17" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch17" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00607072 -0.00625 -0.00128335" quat="0.978377 0 -0.20683 0">
                  <body name="index_taxel18" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide18" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel18" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch18" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00607072 -0.00375 -0.00128335" quat="0.978377 0 -0.20683 0">
                  <body name="index_taxel19" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide19" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel19" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch19" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00607072 -0.00125 -0.00128335" quat="0.978377 0 -0.20683 0">
                  <body name="index_taxel20" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide20" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel20" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch20" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00607072 0.00125 -0.00128335" quat="0.978377 0 -0.20683 0">
                  <body name="index_taxel21" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide21" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel21" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch21" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00607072 0.00375 -0.00128335" quat="0.978377 0 -0.20683 0">
                  <body name="index_taxel22" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide22" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel22" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch22" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00607072 0.00625 -0.00128335" quat="0.978377 0 -0.20683 0">
                  <body name="index_taxel23" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide23" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel23" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch23" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00371106 -0.00625 -0.000466314" quat="0.992198 0 -0.124675 0">
                  <body name="index_taxel24" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide24" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel24" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch24" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00371106 -0.00375 -0.000466314" quat="0.992198 0 -0.124675 0">
                  <body name="index_taxel25" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide25" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel25" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch25" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00371106 -0.00125 -0.000466314" quat="0.992198 0 -0.124675 0">
                  <body name="index_taxel26" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide26" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel26" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch26" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00371106 0.00125 -0.000466314" quat="0.992198 0 -0.124675 0">
                  <body name="index_taxel27" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide27" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel27" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch27" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00371106 0.00375 -0.000466314" quat="0.992198 0 -0.124675 0">
                  <body name="index_taxel28" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide28" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel28" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch28" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00371106 0.00625 -0.000466314" quat="0.992198 0 -0.124675 0">
                  <body name="index_taxel29" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide29" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel29" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch29" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00124855 -0.00625 -5.20532e-05" quat="0.999132 0 -0.0416546 0">
                  <body name="index_taxel30" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide30" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel30" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch30" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00124855 -0.00375 -5.20532e-05" quat="0.999132 0 -0.0416546 0">
                  <body name="index_taxel31" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide31" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel31" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch31" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00124855 -0.00125 -5.20532e-05" quat="0.999132 0 -0.0416546 0">
                  <body name="index_taxel32" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide32" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel32" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch32" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00124855 0.00125 -5.20532e-05" quat="0.999132 0 -0.0416546 0">
                  <body name="index_taxel33" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide33" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel33" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch33" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00124855 0.00375 -5.20532e-05" quat="0.999132 0 -0.0416546 0">
                  <body name="index_taxel34" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide34" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel34" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch34" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00124855 0.00625 -5.20532e-05" quat="0.999132 0 -0.0416546 0">
                  <body name="index_taxel35" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide35" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel35" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch35" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00124855 -0.00625 -5.20532e-05" quat="0.999132 0 0.0416546 0">
                  <body name="index_taxel36" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide36" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel36" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch36" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00124855 -0.00375 -5.20532e-05" quat="0.999132 0 0.0416546 0">
                  <body name="index_taxel37" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide37" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel37" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch37" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00124855 -0.00125 -5.20532e-05" quat="0.999132 0 0.0416546 0">
                  <body name="index_taxel38" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide38" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel38" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch38" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00124855 0.00125 -5.20532e-05" quat="0.999132 0 0.0416546 0">
                  <body name="index_taxel39" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide39" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel39" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch39" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00124855 0.00375 -5.20532e-05" quat="0.999132 0 0.0416546 0">
                  <body name="index_taxel40" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide40" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel40" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch40" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00124855 0.00625 -5.20532e-05" quat="0.999132 0 0.0416546 0">
                  <body name="index_taxel41" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide41" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel41" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch41" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00371106 -0.00625 -0.000466314" quat="0.992198 0 0.124675 0">
                  <body name="index_taxel42" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide42" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel42" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch42" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00371106 -0.00375 -0.000466314" quat="0.992198 0 0.124675 0">
                  <body name="index_taxel43" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide43" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel43" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch43" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00371106 -0.00125 -0.000466314" quat="0.992198 0 0.124675 0">
                  <body name="index_taxel44" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide44" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel44" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch44" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00371106 0.00125 -0.000466314" quat="0.992198 0 0.124675 0">
                  <body name="index_taxel45" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide45" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel45" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch45" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00371106 0.00375 -0.000466314" quat="0.992198 0 0.124675 0">
                  <body name="index_taxel46" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide46" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel46" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch46" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00371106 0.00625 -0.000466314" quat="0.992198 0 0.124675 0">
                  <body name="index_taxel47" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide47" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel47" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch47" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00607072 -0.00625 -0.00128335" quat="0.978377 0 0.20683 0">
                  <body name="index_taxel48" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide48" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel48" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch48" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00607072 -0.00375 -0.00128335" quat="0.978377 0 0.20683 0">
                  <body name="index_taxel49" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide49" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel49" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch49" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00607072 -0.00125 -0.00128335" quat="0.978377 0 0.20683 0">
                  <body name="index_taxel50" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide50" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel50" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch50" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00607072 0.00125 -0.00128335" quat="0.978377 0 0.20683 0">
                  <body name="index_taxel51" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide51" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel51" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch51" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00607072 0.00375 -0.00128335" quat="0.978377 0 0.20683 0">
                  <body name="index_taxel52" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide52" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel52" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch52" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00607072 0.00625 -0.00128335" quat="0.978377 0 0.20683 0">
                  <body name="index_taxel53" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide53" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel53" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch53" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00826214 -0.00625 -0.00248053" quat="0.957766 0 0.287549 0">
                  <body name="index_taxel54" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide54" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel54" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch54" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00826214 -0.00375 -0.00248053" quat="0.957766 0 0.287549 0">
                  <body name="index_taxel55" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide55" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel55" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch55" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00826214 -0.00125 -0.00248053" quat="0.957766 0 0.287549 0">
                  <body name="index_taxel56" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide56" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel56" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch56" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00826214 0.00125 -0.00248053" quat="0.957766 0 0.287549 0">
                  <body name="index_taxel57" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide57" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel57" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch57" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00826214 0.00375 -0.00248053" quat="0.957766 0 0.287549 0">
                  <body name="index_taxel58" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide58" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel58" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch58" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00826214 0.00625 -0.00248053" quat="0.957766 0 0.287549 0">
                  <body name="index_taxel59" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide59" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel59" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch59" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.0102246 -0.00625 -0.00402467" quat="0.930508 0 0.366273 0">
                  <body name="index_taxel60" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide60" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel60" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch60" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.0102246 -0.00375 -0.00402467" quat="0.930508 0 0.366273 0">
                  <body name="index_taxel61" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide61" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel61" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch61" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.0102246 -0.00125 -0.00402467" quat="0.930508 0 0.366273 0">
                  <body name="index_taxel62" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide62" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel62" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch62" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.0102246 0.00125 -0.00402467" quat="0.930508 0 0.366273 0">
                  <body name="index_taxel63" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide63" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel63" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch63" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.0102246 0.00375 -0.00402467" quat="0.930508 0 0.366273 0">
                  <body name="index_taxel64" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide64" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel64" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch64" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.0102246 0.00625 -0.00402467" quat="0.930508 0 0.366273 0">
                  <body name="index_taxel65" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide65" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel65" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch65" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.0119037 -0.00625 -0.00587297" quat="0.896791 0 0.442454 0">
                  <body name="index_taxel66" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide66" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel66" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch66" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.0119037 -0.00375 -0.00587297" quat="0.896791 0 0.442454 0">
                  <body name="index_taxel67" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide67" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel67" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch67" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.0119037 -0.00125 -0.00587297" quat="0.896791 0 0.442454 0">
                  <body name="index_taxel68" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide68" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel68" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch68" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.0119037 0.00125 -0.00587297" quat="0.896791 0 0.442454 0">
                  <body name="index_taxel69" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide69" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel69" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch69" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.0119037 0.00375 -0.00587297" quat="0.896791 0 0.442454 0">
                  <body name="index_taxel70" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide70" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel70" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch70" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.0119037 0.00625 -0.00587297" quat="0.896791 0 0.442454 0">
                  <body name="index_taxel71" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="index_slide71" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="index_taxel71" class="index_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="index_touch71" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
              </body>
            </frame>
          </body>
        </body>
      </body>
      <body name="thumb_root" pos="-0.035 0 -0.01" gravcomp="1">
        <joint name="thumb_j0" range="-0.3 0.3" axis="1 0 0"/>
        <joint name="thumb_j1" range="-0.4 1.2" axis="0 -1 0"/>
        <geom class="link" size="0.006 0.02" pos="0 0 -0.02"/>
        <body name="thumb_mid" pos="0 0 -0.04" gravcomp="1">
          <joint name="thumb_j2" range="-0.2 1.3" axis="0 -1 0"/>
          <geom class="link" size="0.006 0.015" pos="0 0 -0.015"/>
          <body name="thumb_tip" pos="0 0 -0.03" gravcomp="1">
            <joint name="thumb_j3" range="-0.2 1.3" axis="0 -1 0"/>
            <geom class="link" size="0.006 0.01" pos="0 0 -0.01"/>
            <site name="thumb_tip" size="0.002" pos="0.006 0 -0.012"/>
            <frame pos="0.0075 0 -0.012" quat="0.707107 0 0.707107 0">
              <body name="thumb_pad" gravcomp="1">
                <frame pos="-0.0119037 -0.00625 -0.00587297" quat="0.896791 0 -0.442454 0">
                  <geom name="thumb_base0" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.0119037 -0.00375 -0.00587297" quat="0.896791 0 -0.442454 0">
                  <geom name="thumb_base1" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.0119037 -0.00125 -0.00587297" quat="0.896791 0 -0.442454 0">
                  <geom name="thumb_base2" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.0119037 0.00125 -0.00587297" quat="0.896791 0 -0.442454 0">
                  <geom name="thumb_base3" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.0119037 0.00375 -0.00587297" quat="0.896791 0 -0.442454 0">
                  <geom name="thumb_base4" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.0119037 0.00625 -0.00587297" quat="0.896791 0 -0.442454 0">
                  <geom name="thumb_base5" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.0102246 -0.00625 -0.00402467" quat="0.930508 0 -0.366273 0">
                  <geom name="thumb_base6" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.0102246 -0.00375 -0.00402467" quat="0.930508 0 -0.366273 0">
                  <geom name="thumb_base7" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.0102246 -0.00125 -0.00402467" quat="0.930508 0 -0.366273 0">
                  <geom name="thumb_base8" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.0102246 0.00125 -0.00402467" quat="0.930508 0 -0.366273 0">
                  <geom name="thumb_base9" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.0102246 0.00375 -0.00402467" quat="0.930508 0 -0.366273 0">
                  <geom name="thumb_base10" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.0102246 0.00625 -0.00402467" quat="0.930508 0 -0.366273 0">
                  <geom name="thumb_base11" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00826214 -0.00625 -0.00248053" quat="0.957766 0 -0.287549 0">
                  <geom name="thumb_base12" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00826214 -0.00375 -0.00248053" quat="0.957766 0 -0.287549 0">
                  <geom name="thumb_base13" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00826214 -0.00125 -0.00248053" quat="0.957766 0 -0.287549 0">
                  <geom name="thumb_base14" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00826214 0.00125 -0.00248053" quat="0.957766 0 -0.287549 0">
                  <geom name="thumb_base15" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00826214 0.00375 -0.00248053" quat="0.957766 0 -0.287549 0">
                  <geom name="thumb_base16" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00826214 0.00625 -0.00248053" quat="0.957766 0 -0.287549 0">
                  <geom name="thumb_base17" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00607072 -0.00625 -0.00128335" quat="0.978377 0 -0.20683 0">
                  <geom name="thumb_base18" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00607072 -0.00375 -0.00128335" quat="0.978377 0 -0.20683 0">
                  <geom name="thumb_base19" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00607072 -0.00125 -0.00128335" quat="0.978377 0 -0.20683 0">
                  <geom name="thumb_base20" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00607072 0.00125 -0.00128335" quat="0.978377 0 -0.20683 0">
                  <geom name="thumb_base21" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00607072 0.00375 -0.00128335" quat="0.978377 0 -0.20683 0">
                  <geom name="thumb_base22" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00607072 0.00625 -0.00128335" quat="0.978377 0 -0.20683 0">
                  <geom name="thumb_base23" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00371106 -0.00625 -0.000466314" quat="0.992198 0 -0.124675 0">
                  <geom name="thumb_base24" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00371106 -0.00375 -0.000466314" quat="0.992198 0 -0.124675 0">
                  <geom name="thumb_base25" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00371106 -0.00125 -0.000466314" quat="0.992198 0 -0.124675 0">
                  <geom name="thumb_base26" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00371106 0.00125 -0.000466314" quat="0.992198 0 -0.124675 0">
                  <geom name="thumb_base27" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00371106 0.00375 -0.000466314" quat="0.992198 0 -0.124675 0">
                  <geom name="thumb_base28" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00371106 0.00625 -0.000466314" quat="0.992198 0 -0.124675 0">
                  <geom name="thumb_base29" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00124855 -0.00625 -5.20532e-05" quat="0.999132 0 -0.0416546 0">
                  <geom name="thumb_base30" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00124855 -0.00375 -5.20532e-05" quat="0.999132 0 -0.0416546 0">
                  <geom name="thumb_base31" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00124855 -0.00125 -5.20532e-05" quat="0.999132 0 -0.0416546 0">
                  <geom name="thumb_base32" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00124855 0.00125 -5.20532e-05" quat="0.999132 0 -0.0416546 0">
                  <geom name="thumb_base33" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00124855 0.00375 -5.20532e-05" quat="0.999132 0 -0.0416546 0">
                  <geom name="thumb_base34" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.00124855 0.00625 -5.20532e-05" quat="0.999132 0 -0.0416546 0">
                  <geom name="thumb_base35" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00124855 -0.00625 -5.20532e-05" quat="0.999132 0 0.0416546 0">
                  <geom name="thumb_base36" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00124855 -0.00375 -5.20532e-05" quat="0.999132 0 0.0416546 0">
                  <geom name="thumb_base37" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00124855 -0.00125 -5.20532e-05" quat="0.999132 0 0.0416546 0">
                  <geom name="thumb_base38" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00124855 0.00125 -5.20532e-05" quat="0.999132 0 0.0416546 0">
                  <geom name="thumb_base39" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00124855 0.00375 -5.20532e-05" quat="0.999132 0 0.0416546 0">
                  <geom name="thumb_base40" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00124855 0.00625 -5.20532e-05" quat="0.999132 0 0.0416546 0">
                  <geom name="thumb_base41" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00371106 -0.00625 -0.000466314" quat="0.992198 0 0.124675 0">
                  <geom name="thumb_base42" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00371106 -0.00375 -0.000466314" quat="0.992198 0 0.124675 0">
                  <geom name="thumb_base43" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00371106 -0.00125 -0.000466314" quat="0.992198 0 0.124675 0">
                  <geom name="thumb_base44" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00371106 0.00125 -0.000466314" quat="0.992198 0 0.124675 0">
                  <geom name="thumb_base45" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00371106 0.00375 -0.000466314" quat="0.992198 0 0.124675 0">
                  <geom name="thumb_base46" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00371106 0.00625 -0.000466314" quat="0.992198 0 0.124675 0">
                  <geom name="thumb_base47" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00607072 -0.00625 -0.00128335" quat="0.978377 0 0.20683 0">
                  <geom name="thumb_base48" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00607072 -0.00375 -0.00128335" quat="0.978377 0 0.20683 0">
                  <geom name="thumb_base49" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00607072 -0.00125 -0.00128335" quat="0.978377 0 0.20683 0">
                  <geom name="thumb_base50" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00607072 0.00125 -0.00128335" quat="0.978377 0 0.20683 0">
                  <geom name="thumb_base51" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00607072 0.00375 -0.00128335" quat="0.978377 0 0.20683 0">
                  <geom name="thumb_base52" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00607072 0.00625 -0.00128335" quat="0.978377 0 0.20683 0">
                  <geom name="thumb_base53" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00826214 -0.00625 -0.00248053" quat="0.957766 0 0.287549 0">
                  <geom name="thumb_base54" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00826214 -0.00375 -0.00248053" quat="0.957766 0 0.287549 0">
                  <geom name="thumb_base55" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00826214 -0.00125 -0.00248053" quat="0.957766 0 0.287549 0">
                  <geom name="thumb_base56" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00826214 0.00125 -0.00248053" quat="0.957766 0 0.287549 0">
                  <geom name="thumb_base57" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00826214 0.00375 -0.00248053" quat="0.957766 0 0.287549 0">
                  <geom name="thumb_base58" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.00826214 0.00625 -0.00248053" quat="0.957766 0 0.287549 0">
                  <geom name="thumb_base59" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.0102246 -0.00625 -0.00402467" quat="0.930508 0 0.366273 0">
                  <geom name="thumb_base60" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.0102246 -0.00375 -0.00402467" quat="0.930508 0 0.366273 0">
                  <geom name="thumb_base61" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.0102246 -0.00125 -0.00402467" quat="0.930508 0 0.366273 0">
                  <geom name="thumb_base62" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.0102246 0.00125 -0.00402467" quat="0.930508 0 0.366273 0">
                  <geom name="thumb_base63" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.0102246 0.00375 -0.00402467" quat="0.930508 0 0.366273 0">
                  <geom name="thumb_base64" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.0102246 0.00625 -0.00402467" quat="0.930508 0 0.366273 0">
                  <geom name="thumb_base65" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.0119037 -0.00625 -0.00587297" quat="0.896791 0 0.442454 0">
                  <geom name="thumb_base66" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.0119037 -0.00375 -0.00587297" quat="0.896791 0 0.442454 0">
                  <geom name="thumb_base67" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.0119037 -0.00125 -0.00587297" quat="0.896791 0 0.442454 0">
                  <geom name="thumb_base68" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.0119037 0.00125 -0.00587297" quat="0.896791 0 0.442454 0">
                  <geom name="thumb_base69" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.0119037 0.00375 -0.00587297" quat="0.896791 0 0.442454 0">
                  <geom name="thumb_base70" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="0.0119037 0.00625 -0.00587297" quat="0.896791 0 0.442454 0">
                  <geom name="thumb_base71" class="thumb_base" size="0.0009 0.0009 0.0004" pos="0 0 -0.0015" solref="0.003"/>
                </frame>
                <frame pos="-0.0119037 -0.00625 -0.00587297" quat="0.896791 0 -0.442454 0">
                  <body name="thumb_taxel0" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide0" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel0" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch0" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.0119037 -0.00375 -0.00587297" quat="0.896791 0 -0.442454 0">
                  <body name="thumb_taxel1" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide1" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel1" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch1" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.0119037 -0.00125 -0.00587297" quat="0.896791 0 -0.442454 0">
                  <body name="thumb_taxel2" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide2" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel2" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch2" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.0119037 0.00125 -0.00587297" quat="0.896791 0 -0.442454 0">
                  <body name="thumb_taxel3" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide3" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel3" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch3" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.0119037 0.00375 -0.00587297" quat="0.896791 0 -0.442454 0">
                  <body name="thumb_taxel4" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide4" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel4" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch4" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.0119037 0.00625 -0.00587297" quat="0.896791 0 -0.442454 0">
                  <body name="thumb_taxel5" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide5" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel5" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch5" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.0102246 -0.00625 -0.00402467" quat="0.930508 0 -0.366273 0">
                  <body name="thumb_taxel6" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide6" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel6" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch6" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.0102246 -0.00375 -0.00402467" quat="0.930508 0 -0.366273 0">
                  <body name="thumb_taxel7" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide7" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel7" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch7" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.0102246 -0.00125 -0.00402467" quat="0.930508 0 -0.366273 0">
                  <body name="thumb_taxel8" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide8" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel8" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch8" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.0102246 0.00125 -0.00402467" quat="0.930508 0 -0.366273 0">
                  <body name="thumb_taxel9" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide9" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel9" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch9" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.0102246 0.00375 -0.00402467" quat="0.930508 0 -0.366273 0">
                  <body name="thumb_taxel10" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide10" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel10" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch10" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.0102246 0.00625 -0.00402467" quat="0.930508 0 -0.366273 0">
                  <body name="thumb_taxel11" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide11" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel11" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch11" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00826214 -0.00625 -0.00248053" quat="0.957766 0 -0.287549 0">
                  <body name="thumb_taxel12" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide12" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel12" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch12" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00826214 -0.00375 -0.00248053" quat="0.957766 0 -0.287549 0">
                  <body name="thumb_taxel13" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide13" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel13" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch13" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00826214 -0.00125 -0.00248053" quat="0.957766 0 -0.287549 0">
                  <body name="thumb_taxel14" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide14" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel14" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch14" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00826214 0.00125 -0.00248053" quat="0.957766 0 -0.287549 0">
                  <body name="thumb_taxel15" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide15" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel15" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch15" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00826214 0.00375 -0.00248053" quat="0.957766 0 -0.287549 0">
                  <body name="thumb_taxel16" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide16" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel16" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch16" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00826214 0.00625 -0.00248053" quat="0.957766 0 -0.287549 0">
                  <body name="thumb_taxel17" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide17" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel17" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch17" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00607072 -0.00625 -0.00128335" quat="0.978377 0 -0.20683 0">
                  <body name="thumb_taxel18" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide18" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel18" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch18" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00607072 -0.00375 -0.00128335" quat="0.978377 0 -0.20683 0">
                  <body name="thumb_taxel19" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide19" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel19" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch19" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00607072 -0.00125 -0.00128335" quat="0.978377 0 -0.20683 0">
                  <body name="thumb_taxel20" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide20" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel20" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch20" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00607072 0.00125 -0.00128335" quat="0.978377 0 -0.20683 0">
                  <body name="thumb_taxel21" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide21" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel21" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch21" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00607072 0.00375 -0.00128335" quat="0.978377 0 -0.20683 0">
                  <body name="thumb_taxel22" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide22" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel22" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch22" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00607072 0.00625 -0.00128335" quat="0.978377 0 -0.20683 0">
                  <body name="thumb_taxel23" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide23" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel23" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch23" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00371106 -0.00625 -0.000466314" quat="0.992198 0 -0.124675 0">
                  <body name="thumb_taxel24" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide24" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel24" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch24" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00371106 -0.00375 -0.000466314" quat="0.992198 0 -0.124675 0">
                  <body name="thumb_taxel25" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide25" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel25" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch25" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00371106 -0.00125 -0.000466314" quat="0.992198 0 -0.124675 0">
                  <body name="thumb_taxel26" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide26" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel26" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch26" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00371106 0.00125 -0.000466314" quat="0.992198 0 -0.124675 0">
                  <body name="thumb_taxel27" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide27" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel27" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch27" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00371106 0.00375 -0.000466314" quat="0.992198 0 -0.124675 0">
                  <body name="thumb_taxel28" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide28" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel28" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch28" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00371106 0.00625 -0.000466314" quat="0.992198 0 -0.124675 0">
                  <body name="thumb_taxel29" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide29" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel29" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch29" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00124855 -0.00625 -5.20532e-05" quat="0.999132 0 -0.0416546 0">
                  <body name="thumb_taxel30" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide30" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel30" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch30" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00124855 -0.00375 -5.20532e-05" quat="0.999132 0 -0.0416546 0">
                  <body name="thumb_taxel31" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide31" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel31" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch31" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00124855 -0.00125 -5.20532e-05" quat="0.999132 0 -0.0416546 0">
                  <body name="thumb_taxel32" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide32" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel32" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch32" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00124855 0.00125 -5.20532e-05" quat="0.999132 0 -0.0416546 0">
                  <body name="thumb_taxel33" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide33" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel33" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch33" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00124855 0.00375 -5.20532e-05" quat="0.999132 0 -0.0416546 0">
                  <body name="thumb_taxel34" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide34" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel34" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch34" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="-0.00124855 0.00625 -5.20532e-05" quat="0.999132 0 -0.0416546 0">
                  <body name="thumb_taxel35" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide35" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel35" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch35" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00124855 -0.00625 -5.20532e-05" quat="0.999132 0 0.0416546 0">
                  <body name="thumb_taxel36" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide36" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel36" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch36" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00124855 -0.00375 -5.20532e-05" quat="0.999132 0 0.0416546 0">
                  <body name="thumb_taxel37" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide37" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel37" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch37" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00124855 -0.00125 -5.20532e-05" quat="0.999132 0 0.0416546 0">
                  <body name="thumb_taxel38" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide38" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel38" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch38" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00124855 0.00125 -5.20532e-05" quat="0.999132 0 0.0416546 0">
                  <body name="thumb_taxel39" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide39" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel39" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch39" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00124855 0.00375 -5.20532e-05" quat="0.999132 0 0.0416546 0">
                  <body name="thumb_taxel40" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide40" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel40" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch40" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00124855 0.00625 -5.20532e-05" quat="0.999132 0 0.0416546 0">
                  <body name="thumb_taxel41" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide41" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel41" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch41" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00371106 -0.00625 -0.000466314" quat="0.992198 0 0.124675 0">
                  <body name="thumb_taxel42" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide42" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel42" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch42" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00371106 -0.00375 -0.000466314" quat="0.992198 0 0.124675 0">
                  <body name="thumb_taxel43" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide43" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel43" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch43" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00371106 -0.00125 -0.000466314" quat="0.992198 0 0.124675 0">
                  <body name="thumb_taxel44" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide44" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel44" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch44" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00371106 0.00125 -0.000466314" quat="0.992198 0 0.124675 0">
                  <body name="thumb_taxel45" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide45" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel45" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch45" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00371106 0.00375 -0.000466314" quat="0.992198 0 0.124675 0">
                  <body name="thumb_taxel46" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide46" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel46" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch46" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00371106 0.00625 -0.000466314" quat="0.992198 0 0.124675 0">
                  <body name="thumb_taxel47" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide47" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel47" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch47" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00607072 -0.00625 -0.00128335" quat="0.978377 0 0.20683 0">
                  <body name="thumb_taxel48" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide48" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel48" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch48" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00607072 -0.00375 -0.00128335" quat="0.978377 0 0.20683 0">
                  <body name="thumb_taxel49" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide49" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel49" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch49" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00607072 -0.00125 -0.00128335" quat="0.978377 0 0.20683 0">
                  <body name="thumb_taxel50" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide50" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel50" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch50" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00607072 0.00125 -0.00128335" quat="0.978377 0 0.20683 0">
                  <body name="thumb_taxel51" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide51" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel51" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch51" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00607072 0.00375 -0.00128335" quat="0.978377 0 0.20683 0">
                  <body name="thumb_taxel52" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide52" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel52" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch52" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00607072 0.00625 -0.00128335" quat="0.978377 0 0.20683 0">
                  <body name="thumb_taxel53" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide53" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel53" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch53" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00826214 -0.00625 -0.00248053" quat="0.957766 0 0.287549 0">
                  <body name="thumb_taxel54" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide54" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel54" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch54" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00826214 -0.00375 -0.00248053" quat="0.957766 0 0.287549 0">
                  <body name="thumb_taxel55" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide55" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel55" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch55" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00826214 -0.00125 -0.00248053" quat="0.957766 0 0.287549 0">
                  <body name="thumb_taxel56" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide56" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel56" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch56" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00826214 0.00125 -0.00248053" quat="0.957766 0 0.287549 0">
                  <body name="thumb_taxel57" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide57" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel57" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch57" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00826214 0.00375 -0.00248053" quat="0.957766 0 0.287549 0">
                  <body name="thumb_taxel58" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide58" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel58" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch58" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.00826214 0.00625 -0.00248053" quat="0.957766 0 0.287549 0">
                  <body name="thumb_taxel59" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide59" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel59" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch59" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.0102246 -0.00625 -0.00402467" quat="0.930508 0 0.366273 0">
                  <body name="thumb_taxel60" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide60" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel60" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch60" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.0102246 -0.00375 -0.00402467" quat="0.930508 0 0.366273 0">
                  <body name="thumb_taxel61" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide61" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel61" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch61" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.0102246 -0.00125 -0.00402467" quat="0.930508 0 0.366273 0">
                  <body name="thumb_taxel62" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide62" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel62" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch62" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.0102246 0.00125 -0.00402467" quat="0.930508 0 0.366273 0">
                  <body name="thumb_taxel63" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide63" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel63" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch63" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.0102246 0.00375 -0.00402467" quat="0.930508 0 0.366273 0">
                  <body name="thumb_taxel64" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide64" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel64" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch64" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.0102246 0.00625 -0.00402467" quat="0.930508 0 0.366273 0">
                  <body name="thumb_taxel65" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide65" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel65" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch65" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.0119037 -0.00625 -0.00587297" quat="0.896791 0 0.442454 0">
                  <body name="thumb_taxel66" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide66" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel66" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch66" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.0119037 -0.00375 -0.00587297" quat="0.896791 0 0.442454 0">
                  <body name="thumb_taxel67" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide67" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel67" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch67" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.0119037 -0.00125 -0.00587297" quat="0.896791 0 0.442454 0">
                  <body name="thumb_taxel68" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide68" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel68" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch68" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.0119037 0.00125 -0.00587297" quat="0.896791 0 0.442454 0">
                  <body name="thumb_taxel69" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide69" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel69" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch69" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.0119037 0.00375 -0.00587297" quat="0.896791 0 0.442454 0">
                  <body name="thumb_taxel70" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide70" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel70" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch70" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
                <frame pos="0.0119037 0.00625 -0.00587297" quat="0.896791 0 0.442454 0">
                  <body name="thumb_taxel71" pos="0 0 -0.0004" gravcomp="1">
                    <joint name="thumb_slide71" type="slide" stiffness="150" armature="0" damping="0.5"/>
                    <geom name="thumb_taxel71" class="thumb_taxel" size="0.0009 0.0009 0.0004" mass="0.002"/>
                    <site name="thumb_touch71" size="0.00108 0.00108 0.0002" pos="0 0 -0.0004" type="box"/>
                  </body>
                </frame>
              </body>
            </frame>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <general name="hand_x" joint="hand_x" ctrlrange="-0.08 0.08" input="pos" biastype="affine" gainprm="2000" biasprm="0 -2000 -100"/>
    <general name="hand_y" joint="hand_y" ctrlrange="-0.08 0.08" input="pos" biastype="affine" gainprm="2000" biasprm="0 -2000 -100"/>
    <general name="hand_z" joint="hand_z" ctrlrange="-0.05 0.15" input="pos" biastype="affine" gainprm="2000" biasprm="0 -2000 -100"/>
    <general name="index_j0" joint="index_j0" ctrlrange="-0.3 0.3" input="pos" biastype="affine" gainprm="3" biasprm="0 -3 -0.1"/>
    <general name="index_j1" joint="index_j1" ctrlrange="-0.4 1.2" input="pos" biastype="affine" gainprm="3" biasprm="0 -3 -0.1"/>
    <general name="index_j2" joint="index_j2" ctrlrange="-0.2 1.3" input="pos" biastype="affine" gainprm="3" biasprm="0 -3 -0.1"/>
    <general name="index_j3" joint="index_j3" ctrlrange="-0.2 1.3" input="pos" biastype="affine" gainprm="3" biasprm="0 -3 -0.1"/>
    <general name="thumb_j0" joint="thumb_j0" ctrlrange="-0.3 0.3" input="pos" biastype="affine" gainprm="3" biasprm="0 -3 -0.1"/>
    <general name="thumb_j1" joint="thumb_j1" ctrlrange="-0.4 1.2" input="pos" biastype="affine" gainprm="3" biasprm="0 -3 -0.1"/>
    <general name="thumb_j2" joint="thumb_j2" ctrlrange="-0.2 1.3" input="pos" biastype="affine" gainprm="3" biasprm="0 -3 -0.1"/>
    <general name="thumb_j3" joint="thumb_j3" ctrlrange="-0.2 1.3" input="pos" biastype="affine" gainprm="3" biasprm="0 -3 -0.1"/>
  </actuator>

  <sensor>
    <framepos objtype="site" objname="hand" name="hand_pos"/>
    <framepos objtype="site" objname="object" name="object_pos"/>
    <framepos objtype="site" objname="index_tip" name="index_tip"/>
    <framepos objtype="site" objname="thumb_tip" name="thumb_tip"/>
    <jointpos joint="index_j0" name="q_index_j0"/>
    <jointpos joint="index_j1" name="q_index_j1"/>
    <jointpos joint="index_j2" name="q_index_j2"/>
    <jointpos joint="index_j3" name="q_index_j3"/>
    <jointpos joint="thumb_j0" name="q_thumb_j0"/>
    <jointpos joint="thumb_j1" name="q_thumb_j1"/>
    <jointpos joint="thumb_j2" name="q_thumb_j2"/>
    <jointpos joint="thumb_j3" name="q_thumb_j3"/>
    <touch site="index_touch0" name="index_taxel1"/>
    <touch site="index_touch1" name="index_taxel2"/>
    <touch site="index_touch2" name="index_taxel3"/>
    <touch site="index_touch3" name="index_taxel4"/>
    <touch site="index_touch4" name="index_taxel5"/>
    <touch site="index_touch5" name="index_taxel6"/>
    <touch site="index_touch6" name="index_taxel7"/>
    <touch site="index_touch7" name="index_taxel8"/>
    <touch site="index_touch8" name="index_taxel9"/>
    <touch site="index_touch9" name="index_taxel10"/>
    <touch site="index_touch10" name="index_taxel11"/>
    <touch site="index_touch11" name="index_taxel12"/>
    <touch site="index_touch12" name="index_taxel13"/>
    <touch site="index_touch13" name="index_taxel14"/>
    <touch site="index_touch14" name="index_taxel15"/>
    <touch site="index_touch15" name="index_taxel16"/>
    <touch site="index_touch16" name="index_taxel17"/>
    <touch site="index_touch17" name="index_taxel18"/>
    <touch site="index_touch18" name="index_taxel19"/>
    <touch site="index_touch19" name="index_taxel20"/>
    <touch site="index_touch20" name="index_taxel21"/>
    <touch site="index_touch21" name="index_taxel22"/>
    <touch site="index_touch22" name="index_taxel23"/>
    <touch site="index_touch23" name="index_taxel24"/>
    <touch site="index_touch24" name="index_taxel25"/>
    <touch site="index_touch25" name="index_taxel26"/>
    <touch site="index_touch26" name="index_taxel27"/>
    <touch site="index_touch27" name="index_taxel28"/>
    <touch site="index_touch28" name="index_taxel29"/>
    <touch site="index_touch29" name="index_taxel30"/>
    <touch site="index_touch30" name="index_taxel31"/>
    <touch site="index_touch31" name="index_taxel32"/>
    <touch site="index_touch32" name="index_taxel33"/>
    <touch site="index_touch33" name="index_taxel34"/>
    <touch site="index_touch34" name="index_taxel35"/>
    <touch site="index_touch35" name="index_taxel36"/>
    <touch site="index_touch36" name="index_taxel37"/>
    <touch site="index_touch37" name="index_taxel38"/>
    <touch site="index_touch38" name="index_taxel39"/>
    <touch site="index_touch39" name="index_taxel40"/>
    <touch site="index_touch40" name="index_taxel41"/>
    <touch site="index_touch41" name="index_taxel42"/>
    <touch site="index_touch42" name="index_taxel43"/>
    <touch site="index_touch43" name="index_taxel44"/>
    <touch site="index_touch44" name="index_taxel45"/>
    <touch site="index_touch45" name="index_taxel46"/>
    <touch site="index_touch46" name="index_taxel47"/>
    <touch site="index_touch47" name="index_taxel48"/>
    <touch site="index_touch48" name="index_taxel49"/>
    <touch site="index_touch49" name="index_taxel50"/>
    <touch site="index_touch50" name="index_taxel51"/>
    <touch site="index_touch51" name="index_taxel52"/>
    <touch site="index_touch52" name="index_taxel53"/>
    <touch site="index_touch53" name="index_taxel54"/>
    <touch site="index_touch54" name="index_taxel55"/>
    <touch site="index_touch55" name="index_taxel56"/>
    <touch site="index_touch56" name="index_taxel57"/>
    <touch site="index_touch57" name="index_taxel58"/>
    <touch site="index_touch58" name="index_taxel59"/>
    <touch site="index_touch59" name="index_taxel60"/>
    <touch site="index_touch60" name="index_taxel61"/>
    <touch site="index_touch61" name="index_taxel62"/>
    <touch site="index_touch62" name="index_taxel63"/>
    <touch site="index_touch63" name="index_taxel64"/>
    <touch site="index_touch64" name="index_taxel65"/>
    <touch site="index_touch65" name="index_taxel66"/>
    <touch site="index_touch66" name="index_taxel67"/>
    <touch site="index_touch67" name="index_taxel68"/>
    <touch site="index_touch68" name="index_taxel69"/>
    <touch site="index_touch69" name="index_taxel70"/>
    <touch site="index_touch70" name="index_taxel71"/>
    <touch site="index_touch71" name="index_taxel72"/>
    <touch site="thumb_touch0" name="thumb_taxel1"/>
    <touch site="thumb_touch1" name="thumb_taxel2"/>
    <touch site="thumb_touch2" name="thumb_taxel3"/>
    <touch site="thumb_touch3" name="thumb_taxel4"/>
    <touch site="thumb_touch4" name="thumb_taxel5"/>
    <touch site="thumb_touch5" name="thumb_taxel6"/>
    <touch site="thumb_touch6" name="thumb_taxel7"/>
    <touch site="thumb_touch7" name="thumb_taxel8"/>
    <touch site="thumb_touch8" name="thumb_taxel9"/>
    <touch site="thumb_touch9" name="thumb_taxel10"/>
    <touch site="thumb_touch10" name="thumb_taxel11"/>
    <touch site="thumb_touch11" name="thumb_taxel12"/>
    <touch site="thumb_touch12" name="thumb_taxel13"/>
    <touch site="thumb_touch13" name="thumb_taxel14"/>
    <touch site="thumb_touch14" name="thumb_taxel15"/>
    <touch site="thumb_touch15" name="thumb_taxel16"/>
    <touch site="thumb_touch16" name="thumb_taxel17"/>
    <touch site="thumb_touch17" name="thumb_taxel18"/>
    <touch site="thumb_touch18" name="thumb_taxel19"/>
    <touch site="thumb_touch19" name="thumb_taxel20"/>
    <touch site="thumb_touch20" name="thumb_taxel21"/>
    <touch site="thumb_touch21" name="thumb_taxel22"/>
    <touch site="thumb_touch22" name="thumb_taxel23"/>
    <touch site="thumb_touch23" name="thumb_taxel24"/>
    <touch site="thumb_touch24" name="thumb_taxel25"/>
    <touch site="thumb_touch25" name="thumb_taxel26"/>
    <touch site="thumb_touch26" name="thumb_taxel27"/>
    <touch site="thumb_touch27" name="thumb_taxel28"/>
    <touch site="thumb_touch28" name="thumb_taxel29"/>
    <touch site="thumb_touch29" name="thumb_taxel30"/>
    <touch site="thumb_touch30" name="thumb_taxel31"/>
    <touch site="thumb_touch31" name="thumb_taxel32"/>
    <touch site="thumb_touch32" name="thumb_taxel33"/>
    <touch site="thumb_touch33" name="thumb_taxel34"/>
    <touch site="thumb_touch34" name="thumb_taxel35"/>
    <touch site="thumb_touch35" name="thumb_taxel36"/>
    <touch site="thumb_touch36" name="thumb_taxel37"/>
    <touch site="thumb_touch37" name="thumb_taxel38"/>
    <touch site="thumb_touch38" name="thumb_taxel39"/>
    <touch site="thumb_touch39" name="thumb_taxel40"/>
    <touch site="thumb_touch40" name="thumb_taxel41"/>
    <touch site="thumb_touch41" name="thumb_taxel42"/>
    <touch site="thumb_touch42" name="thumb_taxel43"/>
    <touch site="thumb_touch43" name="thumb_taxel44"/>
    <touch site="thumb_touch44" name="thumb_taxel45"/>
    <touch site="thumb_touch45" name="thumb_taxel46"/>
    <touch site="thumb_touch46" name="thumb_taxel47"/>
    <touch site="thumb_touch47" name="thumb_taxel48"/>
    <touch site="thumb_touch48" name="thumb_taxel49"/>
    <touch site="thumb_touch49" name="thumb_taxel50"/>
    <touch site="thumb_touch50" name="thumb_taxel51"/>
    <touch site="thumb_touch51" name="thumb_taxel52"/>
    <touch site="thumb_touch52" name="thumb_taxel53"/>
    <touch site="thumb_touch53" name="thumb_taxel54"/>
    <touch site="thumb_touch54" name="thumb_taxel55"/>
    <touch site="thumb_touch55" name="thumb_taxel56"/>
    <touch site="thumb_touch56" name="thumb_taxel57"/>
    <touch site="thumb_touch57" name="thumb_taxel58"/>
    <touch site="thumb_touch58" name="thumb_taxel59"/>
    <touch site="thumb_touch59" name="thumb_taxel60"/>
    <touch site="thumb_touch60" name="thumb_taxel61"/>
    <touch site="thumb_touch61" name="thumb_taxel62"/>
    <touch site="thumb_touch62" name="thumb_taxel63"/>
    <touch site="thumb_touch63" name="thumb_taxel64"/>
    <touch site="thumb_touch64" name="thumb_taxel65"/>
    <touch site="thumb_touch65" name="thumb_taxel66"/>
    <touch site="thumb_touch66" name="thumb_taxel67"/>
    <touch site="thumb_touch67" name="thumb_taxel68"/>
    <touch site="thumb_touch68" name="thumb_taxel69"/>
    <touch site="thumb_touch69" name="thumb_taxel70"/>
    <touch site="thumb_touch70" name="thumb_taxel71"/>
    <touch site="thumb_touch71" name="thumb_taxel72"/>
  </sensor>
</mujoco>
