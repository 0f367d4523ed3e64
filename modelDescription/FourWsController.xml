<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="FourWsController"
  guid="{c71e5b09-2a8d-4e36-9f14-5b3d0e6a7c04}"
  description="Discrete four-wheel-steering controller: Horiuchi's zero-sideslip law with a per-wheel saturation guard (Wideberg eqs 1.20-1.24)"
  author="sbw4ws developers"
  version="0.1.0"
  generationTool="sbw4ws"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">

  <CoSimulation
    modelIdentifier="FourWsController"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    canNotUseMemoryManagementFunctions="true"
    providesDirectionalDerivative="false"/>

  <UnitDefinitions>
    <Unit name="1"/>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="N/rad"><BaseUnit kg="1" m="1" s="-2" rad="-1"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/><DisplayUnit name="deg/s" factor="57.29577951308232"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>

  <TypeDefinitions>
    <SimpleType name="FourWsMode">
      <Enumeration>
        <Item name="FrontOnly" value="1" description="front steer only (2WS): rear wheels straight"/>
        <Item name="Horiuchi" value="2" description="Horiuchi's 4WS law delta_r = k_delta delta_f + k_Omega r"/>
        <Item name="HoriuchiGuard" value="3" description="Horiuchi's law with the per-wheel saturation guard"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>

  <LogCategories>
    <Category name="logStatusError" description="calls that return fmi2Error or fmi2Fatal, and why"/>
    <Category name="logStatusWarning" description="calls that return fmi2Warning or fmi2Discard, and why"/>
    <Category name="logEvents" description="mode changes, resets, FMU-state operations"/>
    <Category name="logCalls" description="every FMI function call"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>

  <ModelVariables>
    <!-- 1 --><ScalarVariable name="mode" valueReference="0" causality="parameter" variability="fixed" description="FrontOnly (2WS), Horiuchi (4WS) or HoriuchiGuard (4WS with the per-wheel saturation guard)"><Enumeration declaredType="FourWsMode" start="3"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="Ts" valueReference="1" causality="parameter" variability="fixed" description="sample period"><Real unit="s" start="0.001" min="1e-5" max="0.1"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="m" valueReference="2" causality="parameter" variability="fixed" description="vehicle mass (Table 4.2)"><Real unit="kg" start="1573" min="1"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="lf" valueReference="3" causality="parameter" variability="fixed" description="CG to front axle (Table 4.2)"><Real unit="m" start="0.96" min="0.001"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="lr" valueReference="4" causality="parameter" variability="fixed" description="CG to rear axle (Table 4.2)"><Real unit="m" start="1.225" min="0.001"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="C_alpha_f" valueReference="5" causality="parameter" variability="fixed" description="cornering stiffness of one front tyre (Table 4.2)"><Real unit="N/rad" start="58000" min="1"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="C_alpha_r" valueReference="6" causality="parameter" variability="fixed" description="cornering stiffness of one rear tyre (Table 4.2)"><Real unit="N/rad" start="62812" min="1"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="Rw" valueReference="7" causality="parameter" variability="fixed" description="tyre rolling radius, for the guard's hold of guard_hold_revs revolutions"><Real unit="m" start="0.31" min="0.001"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="delta_r_max" valueReference="8" causality="parameter" variability="fixed" description="limit of the rear steer angle (5 deg)"><Real unit="rad" displayUnit="deg" start="0.08726646259971647" min="0" max="0.5"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="v_min" valueReference="9" causality="parameter" variability="fixed" description="speed below which the yaw-rate gain k_Omega fades out"><Real unit="m/s" start="5" min="0.01"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="guard_release" valueReference="10" causality="parameter" variability="fixed" description="utilisation |Fy - C (offsets)| / B below which a guarded wheel's margin counts as returned (hysteresis below the trigger |Fy| / B = 1)"><Real unit="1" start="0.9" min="0" max="1"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="guard_max_offset" valueReference="11" causality="parameter" variability="fixed" description="largest guard offset of a wheel's angle (Wideberg's Results: between 0 and 1 deg)"><Real unit="rad" displayUnit="deg" start="0.017453292519943295" min="0" max="0.1"/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="guard_hold_revs" valueReference="12" causality="parameter" variability="fixed" description="tyre revolutions the margin must stay returned before a guard offset comes back (Wideberg: two)"><Real unit="1" start="2" min="0"/></ScalarVariable>
    <!-- 14 --><ScalarVariable name="v_hold_floor" valueReference="13" causality="parameter" variability="fixed" description="speed floor for counting the hold distance"><Real unit="m/s" start="1" min="0.01"/></ScalarVariable>
    <!-- 15 --><ScalarVariable name="delta_f" valueReference="14" causality="input" variability="continuous" description="front road-wheel angle from the steering"><Real unit="rad" displayUnit="deg" start="0" min="-1" max="1"/></ScalarVariable>
    <!-- 16 --><ScalarVariable name="vx" valueReference="15" causality="input" variability="continuous" description="forward speed"><Real unit="m/s" start="0" min="-200" max="200"/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="yaw_rate" valueReference="16" causality="input" variability="continuous" description="yaw rate"><Real unit="rad/s" start="0" min="-20" max="20"/></ScalarVariable>
    <!-- 18 --><ScalarVariable name="Fz_fl" valueReference="17" causality="input" variability="continuous" description="vertical load of wheel fl"><Real unit="N" start="3900" min="0" max="1e6"/></ScalarVariable>
    <!-- 19 --><ScalarVariable name="Fz_fr" valueReference="18" causality="input" variability="continuous" description="vertical load of wheel fr"><Real unit="N" start="3900" min="0" max="1e6"/></ScalarVariable>
    <!-- 20 --><ScalarVariable name="Fz_rl" valueReference="19" causality="input" variability="continuous" description="vertical load of wheel rl"><Real unit="N" start="3900" min="0" max="1e6"/></ScalarVariable>
    <!-- 21 --><ScalarVariable name="Fz_rr" valueReference="20" causality="input" variability="continuous" description="vertical load of wheel rr"><Real unit="N" start="3900" min="0" max="1e6"/></ScalarVariable>
    <!-- 22 --><ScalarVariable name="Fy_fl" valueReference="21" causality="input" variability="continuous" description="lateral tyre force of wheel fl"><Real unit="N" start="0" min="-1e6" max="1e6"/></ScalarVariable>
    <!-- 23 --><ScalarVariable name="Fy_fr" valueReference="22" causality="input" variability="continuous" description="lateral tyre force of wheel fr"><Real unit="N" start="0" min="-1e6" max="1e6"/></ScalarVariable>
    <!-- 24 --><ScalarVariable name="Fy_rl" valueReference="23" causality="input" variability="continuous" description="lateral tyre force of wheel rl"><Real unit="N" start="0" min="-1e6" max="1e6"/></ScalarVariable>
    <!-- 25 --><ScalarVariable name="Fy_rr" valueReference="24" causality="input" variability="continuous" description="lateral tyre force of wheel rr"><Real unit="N" start="0" min="-1e6" max="1e6"/></ScalarVariable>
    <!-- 26 --><ScalarVariable name="mu" valueReference="25" causality="input" variability="continuous" description="road friction coefficient"><Real unit="1" start="0.85" min="0" max="2"/></ScalarVariable>
    <!-- 27 --><ScalarVariable name="delta_fl" valueReference="26" causality="output" variability="discrete" initial="calculated" description="steer angle command of wheel fl"><Real unit="rad" displayUnit="deg"/></ScalarVariable>
    <!-- 28 --><ScalarVariable name="delta_fr" valueReference="27" causality="output" variability="discrete" initial="calculated" description="steer angle command of wheel fr"><Real unit="rad" displayUnit="deg"/></ScalarVariable>
    <!-- 29 --><ScalarVariable name="delta_rl" valueReference="28" causality="output" variability="discrete" initial="calculated" description="steer angle command of wheel rl"><Real unit="rad" displayUnit="deg"/></ScalarVariable>
    <!-- 30 --><ScalarVariable name="delta_rr" valueReference="29" causality="output" variability="discrete" initial="calculated" description="steer angle command of wheel rr"><Real unit="rad" displayUnit="deg"/></ScalarVariable>
    <!-- 31 --><ScalarVariable name="guard_fl" valueReference="30" causality="output" variability="discrete" initial="calculated" description="the saturation guard is acting on wheel fl"><Boolean/></ScalarVariable>
    <!-- 32 --><ScalarVariable name="guard_fr" valueReference="31" causality="output" variability="discrete" initial="calculated" description="the saturation guard is acting on wheel fr"><Boolean/></ScalarVariable>
    <!-- 33 --><ScalarVariable name="guard_rl" valueReference="32" causality="output" variability="discrete" initial="calculated" description="the saturation guard is acting on wheel rl"><Boolean/></ScalarVariable>
    <!-- 34 --><ScalarVariable name="guard_rr" valueReference="33" causality="output" variability="discrete" initial="calculated" description="the saturation guard is acting on wheel rr"><Boolean/></ScalarVariable>
    <!-- 35 --><ScalarVariable name="delta_r_cmd" valueReference="34" causality="output" variability="discrete" initial="calculated" description="rear steer angle of the 4WS law, before the rear wheels' guard offsets"><Real unit="rad" displayUnit="deg"/></ScalarVariable>
    <!-- 36 --><ScalarVariable name="guard_rate" valueReference="35" causality="parameter" variability="fixed" description="rate at which the guard offsets move (10 deg/s: the full 1 deg in 0.1 s)"><Real unit="rad/s" displayUnit="deg/s" start="0.17453292519943295" min="1e-6" max="10"/></ScalarVariable>
    <!-- 37 --><ScalarVariable name="max_substeps" valueReference="36" causality="parameter" variability="tunable" description="largest number of solver sub-steps plus samples that one fmi2DoStep may take; a longer step is refused with fmi2Error before any work (like CVODE's mxstep)"><Integer start="100000" min="1"/></ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="27" dependencies="15 16 17 18 19 20 21 22 23 24 25 26"/>
      <Unknown index="28" dependencies="15 16 17 18 19 20 21 22 23 24 25 26"/>
      <Unknown index="29" dependencies="15 16 17 18 19 20 21 22 23 24 25 26"/>
      <Unknown index="30" dependencies="15 16 17 18 19 20 21 22 23 24 25 26"/>
      <Unknown index="31" dependencies="15 16 17 18 19 20 21 22 23 24 25 26"/>
      <Unknown index="32" dependencies="15 16 17 18 19 20 21 22 23 24 25 26"/>
      <Unknown index="33" dependencies="15 16 17 18 19 20 21 22 23 24 25 26"/>
      <Unknown index="34" dependencies="15 16 17 18 19 20 21 22 23 24 25 26"/>
      <Unknown index="35" dependencies="15 16 17"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
