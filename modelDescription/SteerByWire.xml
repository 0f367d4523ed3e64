<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="SteerByWire"
  guid="{5b1d3f4e-8a2c-4e7b-9d61-2f0c7a9e5b01}"
  description="Steer-by-wire column/motor plant: hand wheel with feedback motor M1, road-wheel actuator with motor M2, rack and pinion to the front wheels; or the mechanical column of the thesis for reference"
  author="sbw4ws developers"
  version="0.1.0"
  generationTool="sbw4ws"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">

  <ModelExchange
    modelIdentifier="SteerByWire"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    canNotUseMemoryManagementFunctions="true"
    providesDirectionalDerivative="true"/>

  <CoSimulation
    modelIdentifier="SteerByWire"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    canNotUseMemoryManagementFunctions="true"
    providesDirectionalDerivative="true"/>

  <UnitDefinitions>
    <Unit name="1"/>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/><DisplayUnit name="deg/s" factor="57.29577951308232"/></Unit>
    <Unit name="rad/s2"><BaseUnit s="-2" rad="1"/></Unit>
    <Unit name="A"><BaseUnit A="1"/></Unit>
    <Unit name="A/s"><BaseUnit A="1" s="-1"/></Unit>
    <Unit name="V"><BaseUnit kg="1" m="2" s="-3" A="-1"/></Unit>
    <Unit name="H"><BaseUnit kg="1" m="2" s="-2" A="-2"/></Unit>
    <Unit name="Ohm"><BaseUnit kg="1" m="2" s="-3" A="-2"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="V.s/rad"><BaseUnit kg="1" m="2" s="-2" A="-1" rad="-1"/></Unit>
    <Unit name="N.m/A"><BaseUnit kg="1" m="2" s="-2" A="-1"/></Unit>
    <Unit name="N.m/rad"><BaseUnit kg="1" m="2" s="-2" rad="-1"/></Unit>
    <Unit name="N.m.s/rad"><BaseUnit kg="1" m="2" s="-1" rad="-1"/></Unit>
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
    <Category name="logCalls" description="every FMI function call with its arguments"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.001" tolerance="1e-6"/>

  <ModelVariables>
    <!-- 1 --><ScalarVariable name="architecture" valueReference="0" causality="parameter" variability="fixed" description="Mechanical column (thesis reference) or steer-by-wire"><Enumeration declaredType="Architecture" start="2"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="J1" valueReference="1" causality="parameter" variability="tunable" description="hand-wheel moment of inertia (Table 4.1)"><Real unit="kg.m2" start="0.04" min="1e-6"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="B1" valueReference="2" causality="parameter" variability="tunable" description="hand-wheel viscous damping to ground (thesis fig. 3.2: about 0)"><Real unit="N.m.s/rad" start="0" min="0"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="K1" valueReference="3" causality="parameter" variability="tunable" description="hand-wheel stiffness to ground, e.g. the driver's grip (thesis fig. 3.2: about 0)"><Real unit="N.m/rad" start="0" min="0"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="L1" valueReference="4" causality="parameter" variability="tunable" description="feedback motor M1 inductance (Table 4.1)"><Real unit="H" start="9.06e-5" min="1e-7"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="R1" valueReference="5" causality="parameter" variability="tunable" description="feedback motor M1 resistance (Table 4.1)"><Real unit="Ohm" start="0.0345" min="1e-6"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="Ke1" valueReference="6" causality="parameter" variability="tunable" description="feedback motor M1 back-EMF constant (Table 4.1)"><Real unit="V.s/rad" start="0.0345" min="0"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="Kt1" valueReference="7" causality="parameter" variability="tunable" description="feedback motor M1 torque constant (lost in Table 4.1; same motor as M2)"><Real unit="N.m/A" start="0.0345" min="0.001"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="J2" valueReference="8" causality="parameter" variability="tunable" description="road-wheel actuator inertia at the pinion (rack mass 32 kg through Rp = 0.008 m)"><Real unit="kg.m2" start="0.002048" min="1e-6"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="B2" valueReference="9" causality="parameter" variability="tunable" description="road-wheel actuator viscous damping at the pinion"><Real unit="N.m.s/rad" start="0.25" min="0"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="K2" valueReference="10" causality="parameter" variability="tunable" description="centring stiffness of the linkage alone at the pinion (the tyres' self-centring is in T_ext); engineering choice"><Real unit="N.m/rad" start="0.5" min="0.01"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="L2" valueReference="11" causality="parameter" variability="tunable" description="road-wheel motor M2 inductance (same motor as M1)"><Real unit="H" start="9.06e-5" min="1e-7"/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="R2" valueReference="12" causality="parameter" variability="tunable" description="road-wheel motor M2 resistance (same motor as M1)"><Real unit="Ohm" start="0.0345" min="1e-6"/></ScalarVariable>
    <!-- 14 --><ScalarVariable name="Ke2" valueReference="13" causality="parameter" variability="tunable" description="road-wheel motor M2 back-EMF constant (Table 4.1)"><Real unit="V.s/rad" start="0.0345" min="0"/></ScalarVariable>
    <!-- 15 --><ScalarVariable name="Kt2" valueReference="14" causality="parameter" variability="tunable" description="road-wheel motor M2 torque constant (Table 4.1)"><Real unit="N.m/A" start="0.0345" min="0"/></ScalarVariable>
    <!-- 16 --><ScalarVariable name="K_col" valueReference="15" causality="parameter" variability="tunable" description="steering column torsional stiffness, Mechanical only (Table 4.1)"><Real unit="N.m/rad" start="172" min="0"/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="B_col" valueReference="16" causality="parameter" variability="tunable" description="steering column damping, Mechanical only (Table 4.1)"><Real unit="N.m.s/rad" start="2.25" min="0"/></ScalarVariable>
    <!-- 18 --><ScalarVariable name="n" valueReference="17" causality="parameter" variability="tunable" description="steering angle ratio: delta_f = theta2 / n (Table 4.1)"><Real unit="1" start="20" min="0.1"/></ScalarVariable>
    <!-- 19 --><ScalarVariable name="Q" valueReference="18" causality="parameter" variability="tunable" description="steering torque ratio of Table 4.1, read as the steer-by-wire feel ratio: the driver feels T_ext / Q through the feedback motor (LqgController); no effect on this plant's mechanics"><Real unit="1" start="10" min="0.1"/></ScalarVariable>
    <!-- 20 --><ScalarVariable name="u_max" valueReference="19" causality="parameter" variability="tunable" description="supply voltage limit: |u1|, |u2| are clipped to it (48 V: at Table 4.1's motor constants the stall torque is Kt u_max / R = 1 N.m per volt)"><Real unit="V" start="48" min="0.001"/></ScalarVariable>
    <!-- 21 --><ScalarVariable name="solver_step" valueReference="20" causality="parameter" variability="fixed" description="largest internal RK4 sub-step in Co-Simulation; at most 2 ms, inside the RK4 stability region of the stiffest mode at the default parameters (docs/fmi.md)"><Real unit="s" start="0.001" min="1e-6" max="0.002"/></ScalarVariable>
    <!-- 22 --><ScalarVariable name="T_hum" valueReference="21" causality="input" variability="continuous" description="driver torque on the hand wheel"><Real unit="N.m" start="0" min="-200" max="200"/></ScalarVariable>
    <!-- 23 --><ScalarVariable name="u1" valueReference="22" causality="input" variability="continuous" description="feedback motor M1 voltage command (SteerByWire only)"><Real unit="V" start="0" min="-1000" max="1000"/></ScalarVariable>
    <!-- 24 --><ScalarVariable name="u2" valueReference="23" causality="input" variability="continuous" description="road-wheel motor M2 voltage command (SteerByWire only)"><Real unit="V" start="0" min="-1000" max="1000"/></ScalarVariable>
    <!-- 25 --><ScalarVariable name="T_ext" valueReference="24" causality="input" variability="continuous" description="steering reaction torque about the front kingpins, from the vehicle"><Real unit="N.m" start="0" min="-100000" max="100000"/></ScalarVariable>
    <!-- 26 --><ScalarVariable name="theta1" valueReference="25" causality="output" variability="continuous" initial="exact" description="hand-wheel angle (state)"><Real unit="rad" displayUnit="deg" nominal="1" start="0"/></ScalarVariable>
    <!-- 27 --><ScalarVariable name="omega1" valueReference="26" causality="output" variability="continuous" initial="exact" description="hand-wheel speed (state)"><Real unit="rad/s" displayUnit="deg/s" nominal="1" start="0"/></ScalarVariable>
    <!-- 28 --><ScalarVariable name="theta2" valueReference="27" causality="output" variability="continuous" initial="exact" description="road-wheel actuator (pinion) angle (state)"><Real unit="rad" displayUnit="deg" nominal="1" start="0"/></ScalarVariable>
    <!-- 29 --><ScalarVariable name="omega2" valueReference="28" causality="output" variability="continuous" initial="exact" description="road-wheel actuator speed (state)"><Real unit="rad/s" displayUnit="deg/s" nominal="1" start="0"/></ScalarVariable>
    <!-- 30 --><ScalarVariable name="i1" valueReference="29" causality="output" variability="continuous" initial="exact" description="feedback motor M1 current (state)"><Real unit="A" nominal="10" start="0"/></ScalarVariable>
    <!-- 31 --><ScalarVariable name="i2" valueReference="30" causality="output" variability="continuous" initial="exact" description="road-wheel motor M2 current (state)"><Real unit="A" nominal="10" start="0"/></ScalarVariable>
    <!-- 32 --><ScalarVariable name="delta_f" valueReference="31" causality="output" variability="continuous" initial="calculated" description="front road-wheel steer angle theta2 / n"><Real unit="rad" displayUnit="deg"/></ScalarVariable>
    <!-- 33 --><ScalarVariable name="T_m1" valueReference="32" causality="output" variability="continuous" initial="calculated" description="feedback motor M1 torque on the hand wheel"><Real unit="N.m"/></ScalarVariable>
    <!-- 34 --><ScalarVariable name="T_m2" valueReference="33" causality="output" variability="continuous" initial="calculated" description="road-wheel motor M2 torque on the actuator"><Real unit="N.m"/></ScalarVariable>
    <!-- 35 --><ScalarVariable name="der(theta1)" valueReference="34" causality="local" variability="continuous" initial="calculated"><Real unit="rad/s" displayUnit="deg/s" derivative="26"/></ScalarVariable>
    <!-- 36 --><ScalarVariable name="der(omega1)" valueReference="35" causality="local" variability="continuous" initial="calculated"><Real unit="rad/s2" derivative="27"/></ScalarVariable>
    <!-- 37 --><ScalarVariable name="der(theta2)" valueReference="36" causality="local" variability="continuous" initial="calculated"><Real unit="rad/s" displayUnit="deg/s" derivative="28"/></ScalarVariable>
    <!-- 38 --><ScalarVariable name="der(omega2)" valueReference="37" causality="local" variability="continuous" initial="calculated"><Real unit="rad/s2" derivative="29"/></ScalarVariable>
    <!-- 39 --><ScalarVariable name="der(i1)" valueReference="38" causality="local" variability="continuous" initial="calculated"><Real unit="A/s" derivative="30"/></ScalarVariable>
    <!-- 40 --><ScalarVariable name="der(i2)" valueReference="39" causality="local" variability="continuous" initial="calculated"><Real unit="A/s" derivative="31"/></ScalarVariable>
    <!-- 41 --><ScalarVariable name="eta" valueReference="40" causality="parameter" variability="tunable" description="back-driving efficiency of the linkage from the kingpins to the pinion: T_ext acts on the pinion as eta T_ext / n (rack-and-pinion 0.8-0.9)"><Real unit="1" start="0.9" min="0.01" max="1"/></ScalarVariable>
    <!-- 42 --><ScalarVariable name="max_substeps" valueReference="41" causality="parameter" variability="tunable" description="largest number of solver sub-steps plus samples that one fmi2DoStep may take; a longer step is refused with fmi2Error before any work (like CVODE's mxstep)"><Integer start="100000" min="1"/></ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="26" dependencies="26"/>
      <Unknown index="27" dependencies="27"/>
      <Unknown index="28" dependencies="28"/>
      <Unknown index="29" dependencies="29"/>
      <Unknown index="30" dependencies="30"/>
      <Unknown index="31" dependencies="31"/>
      <Unknown index="32" dependencies="28"/>
      <Unknown index="33" dependencies="30"/>
      <Unknown index="34" dependencies="31"/>
    </Outputs>
    <Derivatives>
      <Unknown index="35" dependencies="27"/>
      <Unknown index="36" dependencies="22 26 27 28 29 30"/>
      <Unknown index="37" dependencies="29"/>
      <Unknown index="38" dependencies="25 26 27 28 29 31"/>
      <Unknown index="39" dependencies="23 27 30"/>
      <Unknown index="40" dependencies="24 29 31"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="32" dependencies="18 28"/>
      <Unknown index="33" dependencies="1 8 30"/>
      <Unknown index="34" dependencies="1 15 31"/>
      <Unknown index="35" dependencies="27"/>
      <Unknown index="36" dependencies="1 2 3 4 8 16 17 22 26 27 28 29 30"/>
      <Unknown index="37" dependencies="29"/>
      <Unknown index="38" dependencies="1 9 10 11 15 16 17 18 25 26 27 28 29 31 41"/>
      <Unknown index="39" dependencies="1 5 6 7 20 23 27 30"/>
      <Unknown index="40" dependencies="1 12 13 14 20 24 29 31"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
