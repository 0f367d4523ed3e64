<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="LqgController"
  guid="{9a4c2e71-5d3b-4c8f-b1e6-7f20c3d8a403}"
  description="Discrete LQG controller of the steer-by-wire system: Kalman filter with torque disturbance states, LQR from the discrete Riccati equation, seeded Gaussian angle sensors"
  author="sbw4ws developers"
  version="0.1.0"
  generationTool="sbw4ws"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">

  <CoSimulation
    modelIdentifier="LqgController"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    canNotUseMemoryManagementFunctions="true"
    providesDirectionalDerivative="false"/>

  <UnitDefinitions>
    <Unit name="1"/>
    <Unit name="1/(N.m)2"><BaseUnit kg="-2" m="-4" s="4"/></Unit>
    <Unit name="1/(rad.s)2"><BaseUnit rad="-2" s="-2"/></Unit>
    <Unit name="1/V2"><BaseUnit kg="-2" m="-4" s="6" A="2"/></Unit>
    <Unit name="1/rad2"><BaseUnit rad="-2"/></Unit>
    <Unit name="H"><BaseUnit kg="1" m="2" s="-2" A="-2"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="N.m.s/rad"><BaseUnit kg="1" m="2" s="-1" rad="-1"/></Unit>
    <Unit name="N.m/A"><BaseUnit kg="1" m="2" s="-2" A="-1"/></Unit>
    <Unit name="N.m/rad"><BaseUnit kg="1" m="2" s="-2" rad="-1"/></Unit>
    <Unit name="N.m/s0.5"/>
    <Unit name="Ohm"><BaseUnit kg="1" m="2" s="-3" A="-2"/></Unit>
    <Unit name="V"><BaseUnit kg="1" m="2" s="-3" A="-1"/></Unit>
    <Unit name="V.s/rad"><BaseUnit kg="1" m="2" s="-2" A="-1" rad="-1"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/><DisplayUnit name="deg/s" factor="57.29577951308232"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="s2/rad2"><BaseUnit s="2" rad="-2"/></Unit>
  </UnitDefinitions>

  <TypeDefinitions>
    <SimpleType name="Architecture">
      <Enumeration>
        <Item name="Mechanical" value="1" description="steering column joins hand wheel and road-wheel actuator; motors disconnected"/>
        <Item name="SteerByWire" value="2" description="no column; motor M1 gives the driver feedback, motor M2 steers the road wheels"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>

  <LogCategories>
    <Category name="logStatusError" description="calls that return fmi2Error or fmi2Fatal, and why"/>
    <Category name="logStatusWarning" description="calls that return fmi2Warning or fmi2Discard, and why"/>
    <Category name="logEvents" description="mode changes, resets, FMU-state operations"/>
    <Category name="logCalls" description="every FMI function call"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.001"/>

  <ModelVariables>
    <!-- 1 --><ScalarVariable name="architecture" valueReference="0" causality="parameter" variability="fixed" description="Mechanical column (thesis reference) or steer-by-wire"><Enumeration declaredType="Architecture" start="2"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="J1" valueReference="1" causality="parameter" variability="fixed" description="hand-wheel moment of inertia (Table 4.1)"><Real unit="kg.m2" start="0.04" min="1e-6"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="B1" valueReference="2" causality="parameter" variability="fixed" description="hand-wheel viscous damping to ground (thesis fig. 3.2: about 0)"><Real unit="N.m.s/rad" start="0" min="0"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="K1" valueReference="3" causality="parameter" variability="fixed" description="hand-wheel stiffness to ground, e.g. the driver's grip (thesis fig. 3.2: about 0)"><Real unit="N.m/rad" start="0" min="0"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="L1" valueReference="4" causality="parameter" variability="fixed" description="feedback motor M1 inductance (Table 4.1)"><Real unit="H" start="9.06e-5" min="1e-7"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="R1" valueReference="5" causality="parameter" variability="fixed" description="feedback motor M1 resistance (Table 4.1)"><Real unit="Ohm" start="0.0345" min="1e-6"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="Ke1" valueReference="6" causality="parameter" variability="fixed" description="feedback motor M1 back-EMF constant (Table 4.1)"><Real unit="V.s/rad" start="0.0345" min="0"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="Kt1" valueReference="7" causality="parameter" variability="fixed" description="feedback motor M1 torque constant (lost in Table 4.1; same motor as M2)"><Real unit="N.m/A" start="0.0345" min="0.001"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="J2" valueReference="8" causality="parameter" variability="fixed" description="road-wheel actuator inertia at the pinion (rack mass 32 kg through Rp = 0.008 m)"><Real unit="kg.m2" start="0.002048" min="1e-6"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="B2" valueReference="9" causality="parameter" variability="fixed" description="road-wheel actuator viscous damping at the pinion"><Real unit="N.m.s/rad" start="0.25" min="0"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="K2" valueReference="10" causality="parameter" variability="fixed" description="centring stiffness of the linkage alone at the pinion (the tyres' self-centring is in T_ext)"><Real unit="N.m/rad" start="0.5" min="0.01"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="L2" valueReference="11" causality="parameter" variability="fixed" description="road-wheel motor M2 inductance (same motor as M1)"><Real unit="H" start="9.06e-5" min="1e-7"/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="R2" valueReference="12" causality="parameter" variability="fixed" description="road-wheel motor M2 resistance (same motor as M1)"><Real unit="Ohm" start="0.0345" min="1e-6"/></ScalarVariable>
    <!-- 14 --><ScalarVariable name="Ke2" valueReference="13" causality="parameter" variability="fixed" description="road-wheel motor M2 back-EMF constant (Table 4.1)"><Real unit="V.s/rad" start="0.0345" min="0"/></ScalarVariable>
    <!-- 15 --><ScalarVariable name="Kt2" valueReference="14" causality="parameter" variability="fixed" description="road-wheel motor M2 torque constant (Table 4.1)"><Real unit="N.m/A" start="0.0345" min="0"/></ScalarVariable>
    <!-- 16 --><ScalarVariable name="K_col" valueReference="15" causality="parameter" variability="fixed" description="steering column torsional stiffness, Mechanical only (Table 4.1)"><Real unit="N.m/rad" start="172" min="0"/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="B_col" valueReference="16" causality="parameter" variability="fixed" description="steering column damping, Mechanical only (Table 4.1)"><Real unit="N.m.s/rad" start="2.25" min="0"/></ScalarVariable>
    <!-- 18 --><ScalarVariable name="n" valueReference="17" causality="parameter" variability="fixed" description="steering angle ratio: delta_f = theta2 / n (Table 4.1)"><Real unit="1" start="20" min="0.1"/></ScalarVariable>
    <!-- 19 --><ScalarVariable name="Q" valueReference="18" causality="parameter" variability="fixed" description="feel ratio (Table 4.1's steering torque ratio): the feedback motor reproduces the road-wheel motor torque scaled by n / (eta Q), so the driver feels T_ext / Q"><Real unit="1" start="10" min="0.1"/></ScalarVariable>
    <!-- 20 --><ScalarVariable name="u_max" valueReference="19" causality="parameter" variability="fixed" description="supply voltage limit: |u1|, |u2| are clipped to it (48 V: at Table 4.1's motor constants the stall torque is Kt u_max / R = 1 N.m per volt)"><Real unit="V" start="48" min="0.001"/></ScalarVariable>
    <!-- 21 --><ScalarVariable name="Ts" valueReference="20" causality="parameter" variability="fixed" description="sample period of the controller"><Real unit="s" start="0.001" min="1e-5" max="0.1"/></ScalarVariable>
    <!-- 22 --><ScalarVariable name="use_kalman" valueReference="21" causality="parameter" variability="fixed" description="true: LQR on the Kalman estimate (LQG); false: the same LQR on the raw noisy measurements (the thesis's case without LQG)"><Boolean start="true"/></ScalarVariable>
    <!-- 23 --><ScalarVariable name="sigma_theta" valueReference="22" causality="parameter" variability="fixed" description="standard deviation of each angle sensor's Gaussian noise"><Real unit="rad" displayUnit="deg" start="0.001" min="0" max="0.1"/></ScalarVariable>
    <!-- 24 --><ScalarVariable name="seed" valueReference="23" causality="parameter" variability="fixed" description="seed of the sensor noise; the same seed gives the same noise"><Integer start="1" min="0"/></ScalarVariable>
    <!-- 25 --><ScalarVariable name="q_track" valueReference="24" causality="parameter" variability="fixed" description="LQR weight on (theta2 - theta1)^2: the road wheel follows the driver"><Real unit="1/rad2" start="4000" min="0"/></ScalarVariable>
    <!-- 26 --><ScalarVariable name="q_track_rate" valueReference="25" causality="parameter" variability="fixed" description="LQR weight on (omega2 - omega1)^2"><Real unit="s2/rad2" start="0.4" min="0"/></ScalarVariable>
    <!-- 27 --><ScalarVariable name="q_integral" valueReference="26" causality="parameter" variability="fixed" description="LQR weight on the squared integral of theta2 - theta1"><Real unit="1/(rad.s)2" start="100000" min="1"/></ScalarVariable>
    <!-- 28 --><ScalarVariable name="q_feel" valueReference="27" causality="parameter" variability="fixed" description="LQR weight on (Kt1 i1 + n / (eta Q) Kt2 i2 + feel_damping omega1)^2: the driver feels the road"><Real unit="1/(N.m)2" start="100" min="0"/></ScalarVariable>
    <!-- 29 --><ScalarVariable name="eta" valueReference="28" causality="parameter" variability="fixed" description="plant: back-driving efficiency of the linkage, T_ext acts on the pinion as eta T_ext / n (as SteerByWire.eta)"><Real unit="1" start="0.9" min="0.01" max="1"/></ScalarVariable>
    <!-- 30 --><ScalarVariable name="feel_damping" valueReference="29" causality="parameter" variability="fixed" description="extra viscous feel at the hand wheel"><Real unit="N.m.s/rad" start="0.2" min="0"/></ScalarVariable>
    <!-- 31 --><ScalarVariable name="r_u1" valueReference="30" causality="parameter" variability="fixed" description="LQR weight on u1^2"><Real unit="1/V2" start="0.4" min="1e-6"/></ScalarVariable>
    <!-- 32 --><ScalarVariable name="r_u2" valueReference="31" causality="parameter" variability="fixed" description="LQR weight on u2^2"><Real unit="1/V2" start="0.4" min="1e-6"/></ScalarVariable>
    <!-- 33 --><ScalarVariable name="w_hum" valueReference="32" causality="parameter" variability="fixed" description="Kalman: random-walk intensity of the driver torque"><Real unit="N.m/s0.5" start="5" min="0.001"/></ScalarVariable>
    <!-- 34 --><ScalarVariable name="w_ext" valueReference="33" causality="parameter" variability="fixed" description="Kalman: random-walk intensity of the kingpin torque"><Real unit="N.m/s0.5" start="10" min="0.001"/></ScalarVariable>
    <!-- 35 --><ScalarVariable name="theta1" valueReference="34" causality="input" variability="continuous" description="true hand-wheel angle from the plant (the sensor model adds the noise)"><Real unit="rad" displayUnit="deg" start="0" min="-1000" max="1000"/></ScalarVariable>
    <!-- 36 --><ScalarVariable name="theta2" valueReference="35" causality="input" variability="continuous" description="true road-wheel actuator angle from the plant"><Real unit="rad" displayUnit="deg" start="0" min="-1000" max="1000"/></ScalarVariable>
    <!-- 37 --><ScalarVariable name="u1" valueReference="36" causality="output" variability="discrete" initial="calculated" description="feedback motor M1 voltage"><Real unit="V"/></ScalarVariable>
    <!-- 38 --><ScalarVariable name="u2" valueReference="37" causality="output" variability="discrete" initial="calculated" description="road-wheel motor M2 voltage"><Real unit="V"/></ScalarVariable>
    <!-- 39 --><ScalarVariable name="theta1_meas" valueReference="38" causality="output" variability="discrete" initial="calculated" description="measured hand-wheel angle (with sensor noise)"><Real unit="rad" displayUnit="deg"/></ScalarVariable>
    <!-- 40 --><ScalarVariable name="theta2_meas" valueReference="39" causality="output" variability="discrete" initial="calculated" description="measured actuator angle (with sensor noise)"><Real unit="rad" displayUnit="deg"/></ScalarVariable>
    <!-- 41 --><ScalarVariable name="theta1_hat" valueReference="40" causality="output" variability="discrete" initial="calculated" description="estimated hand-wheel angle"><Real unit="rad" displayUnit="deg"/></ScalarVariable>
    <!-- 42 --><ScalarVariable name="omega1_hat" valueReference="41" causality="output" variability="discrete" initial="calculated" description="estimated hand-wheel speed"><Real unit="rad/s" displayUnit="deg/s"/></ScalarVariable>
    <!-- 43 --><ScalarVariable name="theta2_hat" valueReference="42" causality="output" variability="discrete" initial="calculated" description="estimated actuator angle"><Real unit="rad" displayUnit="deg"/></ScalarVariable>
    <!-- 44 --><ScalarVariable name="omega2_hat" valueReference="43" causality="output" variability="discrete" initial="calculated" description="estimated actuator speed"><Real unit="rad/s" displayUnit="deg/s"/></ScalarVariable>
    <!-- 45 --><ScalarVariable name="T_hum_hat" valueReference="44" causality="output" variability="discrete" initial="calculated" description="estimated driver torque"><Real unit="N.m"/></ScalarVariable>
    <!-- 46 --><ScalarVariable name="T_ext_hat" valueReference="45" causality="output" variability="discrete" initial="calculated" description="estimated kingpin (reaction) torque"><Real unit="N.m"/></ScalarVariable>
    <!-- 47 --><ScalarVariable name="max_substeps" valueReference="46" causality="parameter" variability="tunable" description="largest number of solver sub-steps plus samples that one fmi2DoStep may take; a longer step is refused with fmi2Error before any work (like CVODE's mxstep)"><Integer start="100000" min="1"/></ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="37" dependencies="35 36"/>
      <Unknown index="38" dependencies="35 36"/>
      <Unknown index="39" dependencies="35"/>
      <Unknown index="40" dependencies="36"/>
      <Unknown index="41" dependencies="35 36"/>
      <Unknown index="42" dependencies="35 36"/>
      <Unknown index="43" dependencies="35 36"/>
      <Unknown index="44" dependencies="35 36"/>
      <Unknown index="45" dependencies="35 36"/>
      <Unknown index="46" dependencies="35 36"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
