<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Vehicle4WS"
  guid="{3e7a9c21-6b4d-4f0e-a8c5-91d2b7e4f402}"
  description="Passenger car with independent steering of all four wheels (Wideberg): planar motion, roll and pitch, wheel spin, load transfer, Magic Formula or Dugoff tyres, front kingpin torque"
  author="sbw4ws developers"
  version="0.1.0"
  generationTool="sbw4ws"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">

  <ModelExchange
    modelIdentifier="Vehicle4WS"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    canNotUseMemoryManagementFunctions="true"
    providesDirectionalDerivative="true"/>

  <CoSimulation
    modelIdentifier="Vehicle4WS"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    canNotUseMemoryManagementFunctions="true"
    providesDirectionalDerivative="true"/>

  <UnitDefinitions>
    <Unit name="1"/>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="N.m.s/rad"><BaseUnit kg="1" m="2" s="-1" rad="-1"/></Unit>
    <Unit name="N.m/rad"><BaseUnit kg="1" m="2" s="-2" rad="-1"/></Unit>
    <Unit name="N/m"><BaseUnit kg="1" s="-2"/></Unit>
    <Unit name="N/rad"><BaseUnit kg="1" m="1" s="-2" rad="-1"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="kg/m3"><BaseUnit kg="1" m="-3"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/><DisplayUnit name="km/h" factor="3.6"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="m/s3"><BaseUnit m="1" s="-3"/></Unit>
    <Unit name="m2"><BaseUnit m="2"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/><DisplayUnit name="deg/s" factor="57.29577951308232"/><DisplayUnit name="rpm" factor="9.549296585513721"/></Unit>
    <Unit name="rad/s2"><BaseUnit rad="1" s="-2"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="s/m"><BaseUnit s="1" m="-1"/></Unit>
  </UnitDefinitions>

  <TypeDefinitions>
    <SimpleType name="TireModel">
      <Enumeration>
        <Item name="MagicFormula" value="1" description="Pacejka Magic Formula, Wideberg eqs 1.18-1.19, with load sensitivity and combined slip"/>
        <Item name="Dugoff" value="2" description="Dugoff tyre with C_s and A_s of Table 4.2"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>

  <LogCategories>
    <Category name="logStatusError" description="calls that return fmi2Error or fmi2Fatal, and why"/>
    <Category name="logStatusWarning" description="calls that return fmi2Warning or fmi2Discard, and why"/>
    <Category name="logEvents" description="mode changes, resets, FMU-state operations"/>
    <Category name="logCalls" description="every FMI function call"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001" tolerance="1e-6"/>

  <ModelVariables>
    <!-- 1 --><ScalarVariable name="tire_model" valueReference="0" causality="parameter" variability="fixed" description="tyre model: 1 = Magic Formula (Wideberg eqs 1.18-1.19), 2 = Dugoff"><Enumeration declaredType="TireModel" start="1"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="m" valueReference="1" causality="parameter" variability="fixed" description="total vehicle mass (Table 4.2)"><Real unit="kg" start="1573" min="300"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="Iz" valueReference="2" causality="parameter" variability="fixed" description="yaw moment of inertia (Table 4.2)"><Real unit="kg.m2" start="2868" min="0.001"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="lf" valueReference="3" causality="parameter" variability="fixed" description="CG to front axle, the paper's b (Table 4.2)"><Real unit="m" start="0.96" min="0.1"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="lr" valueReference="4" causality="parameter" variability="fixed" description="CG to rear axle, the paper's c (Table 4.2)"><Real unit="m" start="1.225" min="0.1"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="C_alpha_f" valueReference="5" causality="parameter" variability="fixed" description="cornering stiffness of one front tyre at its static load (Table 4.2)"><Real unit="N/rad" start="58000" min="1"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="C_alpha_r" valueReference="6" causality="parameter" variability="fixed" description="cornering stiffness of one rear tyre at its static load (Table 4.2)"><Real unit="N/rad" start="62812" min="1"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="C_s" valueReference="7" causality="parameter" variability="fixed" description="longitudinal slip stiffness of one tyre at its static load (Table 4.2, Dugoff)"><Real unit="N" start="45837" min="1"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="A_s" valueReference="8" causality="parameter" variability="fixed" description="Dugoff adhesion reduction coefficient (Table 4.2)"><Real unit="s/m" start="0.00353" min="0"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="vx0" valueReference="9" causality="parameter" variability="fixed" description="initial forward speed; the wheels start rolling at vx0 / Rw"><Real unit="m/s" displayUnit="km/h" start="20" min="0" max="100"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="track_f" valueReference="10" causality="parameter" variability="fixed" description="front track width"><Real unit="m" start="1.55" min="0.001"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="track_r" valueReference="11" causality="parameter" variability="fixed" description="rear track width"><Real unit="m" start="1.55" min="0.001"/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="h_cg" valueReference="12" causality="parameter" variability="fixed" description="height of the total centre of gravity"><Real unit="m" start="0.55" min="0.1"/></ScalarVariable>
    <!-- 14 --><ScalarVariable name="m_us_f" valueReference="13" causality="parameter" variability="fixed" description="unsprung mass of the front axle (both wheels)"><Real unit="kg" start="80" min="0"/></ScalarVariable>
    <!-- 15 --><ScalarVariable name="m_us_r" valueReference="14" causality="parameter" variability="fixed" description="unsprung mass of the rear axle (both wheels)"><Real unit="kg" start="70" min="0"/></ScalarVariable>
    <!-- 16 --><ScalarVariable name="h_rc_f" valueReference="15" causality="parameter" variability="fixed" description="front roll-centre height"><Real unit="m" start="0.08"/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="h_rc_r" valueReference="16" causality="parameter" variability="fixed" description="rear roll-centre height"><Real unit="m" start="0.12"/></ScalarVariable>
    <!-- 18 --><ScalarVariable name="h_pc" valueReference="17" causality="parameter" variability="fixed" description="pitch-axis height (0: no anti-dive or anti-squat)"><Real unit="m" start="0"/></ScalarVariable>
    <!-- 19 --><ScalarVariable name="Ix" valueReference="18" causality="parameter" variability="fixed" description="roll inertia of the sprung mass about its CG"><Real unit="kg.m2" start="500" min="0.001"/></ScalarVariable>
    <!-- 20 --><ScalarVariable name="Iy" valueReference="19" causality="parameter" variability="fixed" description="pitch inertia of the sprung mass about its CG"><Real unit="kg.m2" start="2400" min="0.001"/></ScalarVariable>
    <!-- 21 --><ScalarVariable name="K_roll_f" valueReference="20" causality="parameter" variability="fixed" description="front roll stiffness"><Real unit="N.m/rad" start="60000" min="0"/></ScalarVariable>
    <!-- 22 --><ScalarVariable name="K_roll_r" valueReference="21" causality="parameter" variability="fixed" description="rear roll stiffness"><Real unit="N.m/rad" start="40000" min="0"/></ScalarVariable>
    <!-- 23 --><ScalarVariable name="C_roll_f" valueReference="22" causality="parameter" variability="fixed" description="front roll damping"><Real unit="N.m.s/rad" start="4200" min="0"/></ScalarVariable>
    <!-- 24 --><ScalarVariable name="C_roll_r" valueReference="23" causality="parameter" variability="fixed" description="rear roll damping"><Real unit="N.m.s/rad" start="2800" min="0"/></ScalarVariable>
    <!-- 25 --><ScalarVariable name="K_pitch" valueReference="24" causality="parameter" variability="fixed" description="pitch stiffness"><Real unit="N.m/rad" start="150000" min="10000"/></ScalarVariable>
    <!-- 26 --><ScalarVariable name="C_pitch" valueReference="25" causality="parameter" variability="fixed" description="pitch damping"><Real unit="N.m.s/rad" start="16000" min="0"/></ScalarVariable>
    <!-- 27 --><ScalarVariable name="Rw" valueReference="26" causality="parameter" variability="fixed" description="effective rolling radius"><Real unit="m" start="0.31" min="0.001"/></ScalarVariable>
    <!-- 28 --><ScalarVariable name="Jw" valueReference="27" causality="parameter" variability="fixed" description="spin inertia of one wheel"><Real unit="kg.m2" start="1.2" min="0.0001"/></ScalarVariable>
    <!-- 29 --><ScalarVariable name="f_roll" valueReference="28" causality="parameter" variability="fixed" description="rolling resistance coefficient"><Real unit="1" start="0.013" min="0"/></ScalarVariable>
    <!-- 30 --><ScalarVariable name="rho_air" valueReference="29" causality="parameter" variability="fixed" description="air density"><Real unit="kg/m3" start="1.225" min="0"/></ScalarVariable>
    <!-- 31 --><ScalarVariable name="Cd" valueReference="30" causality="parameter" variability="fixed" description="drag coefficient"><Real unit="1" start="0.3" min="0"/></ScalarVariable>
    <!-- 32 --><ScalarVariable name="frontal_area" valueReference="31" causality="parameter" variability="fixed" description="frontal area"><Real unit="m2" start="2.2" min="0"/></ScalarVariable>
    <!-- 33 --><ScalarVariable name="mf_C_y" valueReference="32" causality="parameter" variability="fixed" description="Magic Formula shape factor C of Fy"><Real unit="1" start="1.3" min="1.01" max="1.99"/></ScalarVariable>
    <!-- 34 --><ScalarVariable name="mf_E_y" valueReference="33" causality="parameter" variability="fixed" description="Magic Formula curvature factor E of Fy"><Real unit="1" start="-1" max="0.99"/></ScalarVariable>
    <!-- 35 --><ScalarVariable name="mf_C_x" valueReference="34" causality="parameter" variability="fixed" description="Magic Formula shape factor C of Fx"><Real unit="1" start="1.65" min="1.01" max="1.99"/></ScalarVariable>
    <!-- 36 --><ScalarVariable name="mf_E_x" valueReference="35" causality="parameter" variability="fixed" description="Magic Formula curvature factor E of Fx"><Real unit="1" start="-0.5" max="0.99"/></ScalarVariable>
    <!-- 37 --><ScalarVariable name="mf_load_sens" valueReference="36" causality="parameter" variability="fixed" description="load sensitivity of the friction peak per unit relative load change"><Real unit="1" start="-0.1" min="-0.99" max="0.99"/></ScalarVariable>
    <!-- 38 --><ScalarVariable name="mf_Sh_y" valueReference="37" causality="parameter" variability="fixed" description="Magic Formula horizontal shift of Fy"><Real unit="rad" displayUnit="deg" start="0"/></ScalarVariable>
    <!-- 39 --><ScalarVariable name="mf_Sv_y" valueReference="38" causality="parameter" variability="fixed" description="Magic Formula vertical shift of Fy, fraction of its peak"><Real unit="1" start="0"/></ScalarVariable>
    <!-- 40 --><ScalarVariable name="mf_Sh_x" valueReference="39" causality="parameter" variability="fixed" description="Magic Formula horizontal shift of Fx"><Real unit="1" start="0"/></ScalarVariable>
    <!-- 41 --><ScalarVariable name="mf_Sv_x" valueReference="40" causality="parameter" variability="fixed" description="Magic Formula vertical shift of Fx, fraction of its peak"><Real unit="1" start="0"/></ScalarVariable>
    <!-- 42 --><ScalarVariable name="kalpha_peak_load" valueReference="41" causality="parameter" variability="fixed" description="load, in multiples of the static load, at which cornering stiffness peaks"><Real unit="1" start="2" min="0.1"/></ScalarVariable>
    <!-- 43 --><ScalarVariable name="trail0" valueReference="42" causality="parameter" variability="fixed" description="pneumatic trail at small slip and static load"><Real unit="m" start="0.03" min="0"/></ScalarVariable>
    <!-- 44 --><ScalarVariable name="tyre_lat_stiffness" valueReference="43" causality="parameter" variability="fixed" description="lateral carcass stiffness of the tyre"><Real unit="N/m" start="150000" min="1"/></ScalarVariable>
    <!-- 45 --><ScalarVariable name="caster_trail" valueReference="44" causality="parameter" variability="fixed" description="mechanical (caster) trail of the front wheels"><Real unit="m" start="0.02"/></ScalarVariable>
    <!-- 46 --><ScalarVariable name="scrub_radius" valueReference="45" causality="parameter" variability="fixed" description="scrub radius (kingpin offset at the ground, outboard positive)"><Real unit="m" start="0.01"/></ScalarVariable>
    <!-- 47 --><ScalarVariable name="kingpin_incl" valueReference="46" causality="parameter" variability="fixed" description="kingpin inclination"><Real unit="rad" displayUnit="deg" start="0.2"/></ScalarVariable>
    <!-- 48 --><ScalarVariable name="v_eps_kappa" valueReference="47" causality="parameter" variability="fixed" description="low-speed floor of the speed dividing the longitudinal slip"><Real unit="m/s" start="3" min="0.001"/></ScalarVariable>
    <!-- 49 --><ScalarVariable name="v_eps_alpha" valueReference="48" causality="parameter" variability="fixed" description="low-speed floor of the speed dividing the lateral slip"><Real unit="m/s" start="0.5" min="0.001"/></ScalarVariable>
    <!-- 50 --><ScalarVariable name="omega_eps" valueReference="49" causality="parameter" variability="fixed" description="wheel speed below which brake and rolling-resistance torques fade out"><Real unit="rad/s" displayUnit="rpm" start="2" min="0.01"/></ScalarVariable>
    <!-- 51 --><ScalarVariable name="tau_acc" valueReference="50" causality="parameter" variability="fixed" description="time constant of the lagged accelerations used for load transfer"><Real unit="s" start="0.02" min="0.0001"/></ScalarVariable>
    <!-- 52 --><ScalarVariable name="solver_step" valueReference="51" causality="parameter" variability="fixed" description="largest internal RK4 sub-step in Co-Simulation; at most 2 ms, inside the RK4 stability region of the stiffest mode at the default parameters (docs/fmi.md)"><Real unit="s" start="0.001" min="1e-6" max="0.002"/></ScalarVariable>
    <!-- 53 --><ScalarVariable name="delta_fl" valueReference="52" causality="input" variability="continuous" description="steer angle of wheel fl, positive to the left"><Real unit="rad" displayUnit="deg" start="0" min="-1" max="1"/></ScalarVariable>
    <!-- 54 --><ScalarVariable name="delta_fr" valueReference="53" causality="input" variability="continuous" description="steer angle of wheel fr, positive to the left"><Real unit="rad" displayUnit="deg" start="0" min="-1" max="1"/></ScalarVariable>
    <!-- 55 --><ScalarVariable name="delta_rl" valueReference="54" causality="input" variability="continuous" description="steer angle of wheel rl, positive to the left"><Real unit="rad" displayUnit="deg" start="0" min="-1" max="1"/></ScalarVariable>
    <!-- 56 --><ScalarVariable name="delta_rr" valueReference="55" causality="input" variability="continuous" description="steer angle of wheel rr, positive to the left"><Real unit="rad" displayUnit="deg" start="0" min="-1" max="1"/></ScalarVariable>
    <!-- 57 --><ScalarVariable name="T_fl" valueReference="56" causality="input" variability="continuous" description="drive (+) or brake (-) torque at wheel fl"><Real unit="N.m" start="0" min="-100000" max="100000"/></ScalarVariable>
    <!-- 58 --><ScalarVariable name="T_fr" valueReference="57" causality="input" variability="continuous" description="drive (+) or brake (-) torque at wheel fr"><Real unit="N.m" start="0" min="-100000" max="100000"/></ScalarVariable>
    <!-- 59 --><ScalarVariable name="T_rl" valueReference="58" causality="input" variability="continuous" description="drive (+) or brake (-) torque at wheel rl"><Real unit="N.m" start="0" min="-100000" max="100000"/></ScalarVariable>
    <!-- 60 --><ScalarVariable name="T_rr" valueReference="59" causality="input" variability="continuous" description="drive (+) or brake (-) torque at wheel rr"><Real unit="N.m" start="0" min="-100000" max="100000"/></ScalarVariable>
    <!-- 61 --><ScalarVariable name="mu_fl" valueReference="60" causality="input" variability="continuous" description="road friction coefficient under wheel fl"><Real unit="1" start="0.85" min="0" max="2"/></ScalarVariable>
    <!-- 62 --><ScalarVariable name="mu_fr" valueReference="61" causality="input" variability="continuous" description="road friction coefficient under wheel fr"><Real unit="1" start="0.85" min="0" max="2"/></ScalarVariable>
    <!-- 63 --><ScalarVariable name="mu_rl" valueReference="62" causality="input" variability="continuous" description="road friction coefficient under wheel rl"><Real unit="1" start="0.85" min="0" max="2"/></ScalarVariable>
    <!-- 64 --><ScalarVariable name="mu_rr" valueReference="63" causality="input" variability="continuous" description="road friction coefficient under wheel rr"><Real unit="1" start="0.85" min="0" max="2"/></ScalarVariable>
    <!-- 65 --><ScalarVariable name="vx" valueReference="64" causality="output" variability="continuous" initial="calculated" description="forward speed of the CG, body frame (state)"><Real unit="m/s" displayUnit="km/h" nominal="10"/></ScalarVariable>
    <!-- 66 --><ScalarVariable name="vy" valueReference="65" causality="output" variability="continuous" initial="exact" description="lateral speed of the CG, body frame (state)"><Real unit="m/s" nominal="1" start="0"/></ScalarVariable>
    <!-- 67 --><ScalarVariable name="yaw_rate" valueReference="66" causality="output" variability="continuous" initial="exact" description="yaw rate r, positive counter-clockwise seen from above (state)"><Real unit="rad/s" displayUnit="deg/s" nominal="1" start="0"/></ScalarVariable>
    <!-- 68 --><ScalarVariable name="roll" valueReference="67" causality="output" variability="continuous" initial="exact" description="roll angle, positive right side down (state)"><Real unit="rad" displayUnit="deg" nominal="0.1" start="0"/></ScalarVariable>
    <!-- 69 --><ScalarVariable name="roll_rate" valueReference="68" causality="local" variability="continuous" initial="exact" description="roll rate (state)"><Real unit="rad/s" displayUnit="deg/s" nominal="1" start="0"/></ScalarVariable>
    <!-- 70 --><ScalarVariable name="pitch" valueReference="69" causality="output" variability="continuous" initial="exact" description="pitch angle, positive nose down (state)"><Real unit="rad" displayUnit="deg" nominal="0.1" start="0"/></ScalarVariable>
    <!-- 71 --><ScalarVariable name="pitch_rate" valueReference="70" causality="local" variability="continuous" initial="exact" description="pitch rate (state)"><Real unit="rad/s" displayUnit="deg/s" nominal="1" start="0"/></ScalarVariable>
    <!-- 72 --><ScalarVariable name="x" valueReference="71" causality="output" variability="continuous" initial="exact" description="global x position of the CG (state)"><Real unit="m" nominal="100" start="0"/></ScalarVariable>
    <!-- 73 --><ScalarVariable name="y" valueReference="72" causality="output" variability="continuous" initial="exact" description="global y position of the CG (state)"><Real unit="m" nominal="100" start="0"/></ScalarVariable>
    <!-- 74 --><ScalarVariable name="psi" valueReference="73" causality="output" variability="continuous" initial="exact" description="heading angle (state)"><Real unit="rad" displayUnit="deg" nominal="1" start="0"/></ScalarVariable>
    <!-- 75 --><ScalarVariable name="omega_fl" valueReference="74" causality="output" variability="continuous" initial="calculated" description="spin speed of wheel fl (state)"><Real unit="rad/s" displayUnit="rpm" nominal="30"/></ScalarVariable>
    <!-- 76 --><ScalarVariable name="omega_fr" valueReference="75" causality="output" variability="continuous" initial="calculated" description="spin speed of wheel fr (state)"><Real unit="rad/s" displayUnit="rpm" nominal="30"/></ScalarVariable>
    <!-- 77 --><ScalarVariable name="omega_rl" valueReference="76" causality="output" variability="continuous" initial="calculated" description="spin speed of wheel rl (state)"><Real unit="rad/s" displayUnit="rpm" nominal="30"/></ScalarVariable>
    <!-- 78 --><ScalarVariable name="omega_rr" valueReference="77" causality="output" variability="continuous" initial="calculated" description="spin speed of wheel rr (state)"><Real unit="rad/s" displayUnit="rpm" nominal="30"/></ScalarVariable>
    <!-- 79 --><ScalarVariable name="ax_lag" valueReference="78" causality="local" variability="continuous" initial="exact" description="first-order lagged longitudinal acceleration for load transfer (state)"><Real unit="m/s2" nominal="1" start="0"/></ScalarVariable>
    <!-- 80 --><ScalarVariable name="ay_lag" valueReference="79" causality="local" variability="continuous" initial="exact" description="first-order lagged lateral acceleration for load transfer (state)"><Real unit="m/s2" nominal="1" start="0"/></ScalarVariable>
    <!-- 81 --><ScalarVariable name="beta" valueReference="80" causality="output" variability="continuous" initial="calculated" description="sideslip angle atan2(vy, vx)"><Real unit="rad" displayUnit="deg"/></ScalarVariable>
    <!-- 82 --><ScalarVariable name="ax" valueReference="81" causality="output" variability="continuous" initial="calculated" description="longitudinal acceleration of the CG, body frame, centripetal part included"><Real unit="m/s2"/></ScalarVariable>
    <!-- 83 --><ScalarVariable name="ay" valueReference="82" causality="output" variability="continuous" initial="calculated" description="lateral acceleration of the CG, body frame, centripetal part included"><Real unit="m/s2"/></ScalarVariable>
    <!-- 84 --><ScalarVariable name="Fx_fl" valueReference="83" causality="output" variability="continuous" initial="calculated" description="longitudinal tyre force, tyre frame, wheel fl"><Real unit="N"/></ScalarVariable>
    <!-- 85 --><ScalarVariable name="Fx_fr" valueReference="84" causality="output" variability="continuous" initial="calculated" description="longitudinal tyre force, tyre frame, wheel fr"><Real unit="N"/></ScalarVariable>
    <!-- 86 --><ScalarVariable name="Fx_rl" valueReference="85" causality="output" variability="continuous" initial="calculated" description="longitudinal tyre force, tyre frame, wheel rl"><Real unit="N"/></ScalarVariable>
    <!-- 87 --><ScalarVariable name="Fx_rr" valueReference="86" causality="output" variability="continuous" initial="calculated" description="longitudinal tyre force, tyre frame, wheel rr"><Real unit="N"/></ScalarVariable>
    <!-- 88 --><ScalarVariable name="Fy_fl" valueReference="87" causality="output" variability="continuous" initial="calculated" description="lateral tyre force, tyre frame, wheel fl"><Real unit="N"/></ScalarVariable>
    <!-- 89 --><ScalarVariable name="Fy_fr" valueReference="88" causality="output" variability="continuous" initial="calculated" description="lateral tyre force, tyre frame, wheel fr"><Real unit="N"/></ScalarVariable>
    <!-- 90 --><ScalarVariable name="Fy_rl" valueReference="89" causality="output" variability="continuous" initial="calculated" description="lateral tyre force, tyre frame, wheel rl"><Real unit="N"/></ScalarVariable>
    <!-- 91 --><ScalarVariable name="Fy_rr" valueReference="90" causality="output" variability="continuous" initial="calculated" description="lateral tyre force, tyre frame, wheel rr"><Real unit="N"/></ScalarVariable>
    <!-- 92 --><ScalarVariable name="Fz_fl" valueReference="91" causality="output" variability="continuous" initial="calculated" description="vertical wheel load, wheel fl"><Real unit="N"/></ScalarVariable>
    <!-- 93 --><ScalarVariable name="Fz_fr" valueReference="92" causality="output" variability="continuous" initial="calculated" description="vertical wheel load, wheel fr"><Real unit="N"/></ScalarVariable>
    <!-- 94 --><ScalarVariable name="Fz_rl" valueReference="93" causality="output" variability="continuous" initial="calculated" description="vertical wheel load, wheel rl"><Real unit="N"/></ScalarVariable>
    <!-- 95 --><ScalarVariable name="Fz_rr" valueReference="94" causality="output" variability="continuous" initial="calculated" description="vertical wheel load, wheel rr"><Real unit="N"/></ScalarVariable>
    <!-- 96 --><ScalarVariable name="alpha_fl" valueReference="95" causality="output" variability="continuous" initial="calculated" description="slip angle, wheel fl"><Real unit="rad" displayUnit="deg"/></ScalarVariable>
    <!-- 97 --><ScalarVariable name="alpha_fr" valueReference="96" causality="output" variability="continuous" initial="calculated" description="slip angle, wheel fr"><Real unit="rad" displayUnit="deg"/></ScalarVariable>
    <!-- 98 --><ScalarVariable name="alpha_rl" valueReference="97" causality="output" variability="continuous" initial="calculated" description="slip angle, wheel rl"><Real unit="rad" displayUnit="deg"/></ScalarVariable>
    <!-- 99 --><ScalarVariable name="alpha_rr" valueReference="98" causality="output" variability="continuous" initial="calculated" description="slip angle, wheel rr"><Real unit="rad" displayUnit="deg"/></ScalarVariable>
    <!-- 100 --><ScalarVariable name="kappa_fl" valueReference="99" causality="output" variability="continuous" initial="calculated" description="longitudinal slip, wheel fl"><Real unit="1"/></ScalarVariable>
    <!-- 101 --><ScalarVariable name="kappa_fr" valueReference="100" causality="output" variability="continuous" initial="calculated" description="longitudinal slip, wheel fr"><Real unit="1"/></ScalarVariable>
    <!-- 102 --><ScalarVariable name="kappa_rl" valueReference="101" causality="output" variability="continuous" initial="calculated" description="longitudinal slip, wheel rl"><Real unit="1"/></ScalarVariable>
    <!-- 103 --><ScalarVariable name="kappa_rr" valueReference="102" causality="output" variability="continuous" initial="calculated" description="longitudinal slip, wheel rr"><Real unit="1"/></ScalarVariable>
    <!-- 104 --><ScalarVariable name="Mz_fl" valueReference="103" causality="output" variability="continuous" initial="calculated" description="tyre aligning moment, wheel fl"><Real unit="N.m"/></ScalarVariable>
    <!-- 105 --><ScalarVariable name="Mz_fr" valueReference="104" causality="output" variability="continuous" initial="calculated" description="tyre aligning moment, wheel fr"><Real unit="N.m"/></ScalarVariable>
    <!-- 106 --><ScalarVariable name="Mz_rl" valueReference="105" causality="output" variability="continuous" initial="calculated" description="tyre aligning moment, wheel rl"><Real unit="N.m"/></ScalarVariable>
    <!-- 107 --><ScalarVariable name="Mz_rr" valueReference="106" causality="output" variability="continuous" initial="calculated" description="tyre aligning moment, wheel rr"><Real unit="N.m"/></ScalarVariable>
    <!-- 108 --><ScalarVariable name="grip_fl" valueReference="107" causality="output" variability="continuous" initial="calculated" description="force used / force available (0..1), wheel fl"><Real unit="1"/></ScalarVariable>
    <!-- 109 --><ScalarVariable name="grip_fr" valueReference="108" causality="output" variability="continuous" initial="calculated" description="force used / force available (0..1), wheel fr"><Real unit="1"/></ScalarVariable>
    <!-- 110 --><ScalarVariable name="grip_rl" valueReference="109" causality="output" variability="continuous" initial="calculated" description="force used / force available (0..1), wheel rl"><Real unit="1"/></ScalarVariable>
    <!-- 111 --><ScalarVariable name="grip_rr" valueReference="110" causality="output" variability="continuous" initial="calculated" description="force used / force available (0..1), wheel rr"><Real unit="1"/></ScalarVariable>
    <!-- 112 --><ScalarVariable name="T_kingpin_f" valueReference="111" causality="output" variability="continuous" initial="calculated" description="total moment about the two front kingpins (steering reaction torque, positive to the left)"><Real unit="N.m"/></ScalarVariable>
    <!-- 113 --><ScalarVariable name="der(vx)" valueReference="112" causality="local" variability="continuous" initial="calculated"><Real unit="m/s2" derivative="65"/></ScalarVariable>
    <!-- 114 --><ScalarVariable name="der(vy)" valueReference="113" causality="local" variability="continuous" initial="calculated"><Real unit="m/s2" derivative="66"/></ScalarVariable>
    <!-- 115 --><ScalarVariable name="der(yaw_rate)" valueReference="114" causality="local" variability="continuous" initial="calculated"><Real unit="rad/s2" derivative="67"/></ScalarVariable>
    <!-- 116 --><ScalarVariable name="der(roll)" valueReference="115" causality="local" variability="continuous" initial="calculated"><Real unit="rad/s" displayUnit="deg/s" derivative="68"/></ScalarVariable>
    <!-- 117 --><ScalarVariable name="der(roll_rate)" valueReference="116" causality="local" variability="continuous" initial="calculated"><Real unit="rad/s2" derivative="69"/></ScalarVariable>
    <!-- 118 --><ScalarVariable name="der(pitch)" valueReference="117" causality="local" variability="continuous" initial="calculated"><Real unit="rad/s" displayUnit="deg/s" derivative="70"/></ScalarVariable>
    <!-- 119 --><ScalarVariable name="der(pitch_rate)" valueReference="118" causality="local" variability="continuous" initial="calculated"><Real unit="rad/s2" derivative="71"/></ScalarVariable>
    <!-- 120 --><ScalarVariable name="der(x)" valueReference="119" causality="local" variability="continuous" initial="calculated"><Real unit="m/s" derivative="72"/></ScalarVariable>
    <!-- 121 --><ScalarVariable name="der(y)" valueReference="120" causality="local" variability="continuous" initial="calculated"><Real unit="m/s" derivative="73"/></ScalarVariable>
    <!-- 122 --><ScalarVariable name="der(psi)" valueReference="121" causality="local" variability="continuous" initial="calculated"><Real unit="rad/s" displayUnit="deg/s" derivative="74"/></ScalarVariable>
    <!-- 123 --><ScalarVariable name="der(omega_fl)" valueReference="122" causality="local" variability="continuous" initial="calculated"><Real unit="rad/s2" derivative="75"/></ScalarVariable>
    <!-- 124 --><ScalarVariable name="der(omega_fr)" valueReference="123" causality="local" variability="continuous" initial="calculated"><Real unit="rad/s2" derivative="76"/></ScalarVariable>
    <!-- 125 --><ScalarVariable name="der(omega_rl)" valueReference="124" causality="local" variability="continuous" initial="calculated"><Real unit="rad/s2" derivative="77"/></ScalarVariable>
    <!-- 126 --><ScalarVariable name="der(omega_rr)" valueReference="125" causality="local" variability="continuous" initial="calculated"><Real unit="rad/s2" derivative="78"/></ScalarVariable>
    <!-- 127 --><ScalarVariable name="der(ax_lag)" valueReference="126" causality="local" variability="continuous" initial="calculated"><Real unit="m/s3" derivative="79"/></ScalarVariable>
    <!-- 128 --><ScalarVariable name="der(ay_lag)" valueReference="127" causality="local" variability="continuous" initial="calculated"><Real unit="m/s3" derivative="80"/></ScalarVariable>
    <!-- 129 --><ScalarVariable name="max_substeps" valueReference="128" causality="parameter" variability="tunable" description="largest number of solver sub-steps plus samples that one fmi2DoStep may take; a longer step is refused with fmi2Error before any work (like CVODE's mxstep)"><Integer start="100000" min="1"/></ScalarVariable>
    <!-- 130 --><ScalarVariable name="tyre_file_front" valueReference="129" causality="parameter" variability="fixed" description="Magic Formula 5.2/6.1 tyre property file (.tir) of the front tyres, relative to the FMU's resources folder (e.g. tyres/paper_front.tir) or absolute; empty: the tyre of tire_model. A regular file of at most 1 MiB whose forces are finite over its loads and slips. The file's UNLOADED_RADIUS replaces Rw"><String start=""/></ScalarVariable>
    <!-- 131 --><ScalarVariable name="tyre_file_rear" valueReference="130" causality="parameter" variability="fixed" description="Magic Formula 5.2/6.1 tyre property file (.tir) of the rear tyres, relative to the FMU's resources folder (e.g. tyres/paper_rear.tir) or absolute; empty: the tyre of tire_model. A regular file of at most 1 MiB whose forces are finite over its loads and slips. The file's UNLOADED_RADIUS replaces Rw"><String start=""/></ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="65" dependencies="65"/>
      <Unknown index="66" dependencies="66"/>
      <Unknown index="67" dependencies="67"/>
      <Unknown index="68" dependencies="68"/>
      <Unknown index="70" dependencies="70"/>
      <Unknown index="72" dependencies="72"/>
      <Unknown index="73" dependencies="73"/>
      <Unknown index="74" dependencies="74"/>
      <Unknown index="75" dependencies="75"/>
      <Unknown index="76" dependencies="76"/>
      <Unknown index="77" dependencies="77"/>
      <Unknown index="78" dependencies="78"/>
      <Unknown index="81" dependencies="65 66"/>
      <Unknown index="82" dependencies="53 54 55 56 61 62 63 64 65 66 67 68 69 70 71 75 76 77 78 79 80"/>
      <Unknown index="83" dependencies="53 54 55 56 61 62 63 64 65 66 67 68 69 70 71 75 76 77 78 79 80"/>
      <Unknown index="84" dependencies="53 61 65 66 67 68 69 70 71 75 79 80"/>
      <Unknown index="85" dependencies="54 62 65 66 67 68 69 70 71 76 79 80"/>
      <Unknown index="86" dependencies="55 63 65 66 67 68 69 70 71 77 79 80"/>
      <Unknown index="87" dependencies="56 64 65 66 67 68 69 70 71 78 79 80"/>
      <Unknown index="88" dependencies="53 61 65 66 67 68 69 70 71 75 79 80"/>
      <Unknown index="89" dependencies="54 62 65 66 67 68 69 70 71 76 79 80"/>
      <Unknown index="90" dependencies="55 63 65 66 67 68 69 70 71 77 79 80"/>
      <Unknown index="91" dependencies="56 64 65 66 67 68 69 70 71 78 79 80"/>
      <Unknown index="92" dependencies="68 69 70 71 79 80"/>
      <Unknown index="93" dependencies="68 69 70 71 79 80"/>
      <Unknown index="94" dependencies="68 69 70 71 79 80"/>
      <Unknown index="95" dependencies="68 69 70 71 79 80"/>
      <Unknown index="96" dependencies="53 65 66 67"/>
      <Unknown index="97" dependencies="54 65 66 67"/>
      <Unknown index="98" dependencies="55 65 66 67"/>
      <Unknown index="99" dependencies="56 65 66 67"/>
      <Unknown index="100" dependencies="53 65 66 67 75"/>
      <Unknown index="101" dependencies="54 65 66 67 76"/>
      <Unknown index="102" dependencies="55 65 66 67 77"/>
      <Unknown index="103" dependencies="56 65 66 67 78"/>
      <Unknown index="104" dependencies="53 61 65 66 67 68 69 70 71 75 79 80"/>
      <Unknown index="105" dependencies="54 62 65 66 67 68 69 70 71 76 79 80"/>
      <Unknown index="106" dependencies="55 63 65 66 67 68 69 70 71 77 79 80"/>
      <Unknown index="107" dependencies="56 64 65 66 67 68 69 70 71 78 79 80"/>
      <Unknown index="108" dependencies="53 61 65 66 67 68 69 70 71 75 79 80"/>
      <Unknown index="109" dependencies="54 62 65 66 67 68 69 70 71 76 79 80"/>
      <Unknown index="110" dependencies="55 63 65 66 67 68 69 70 71 77 79 80"/>
      <Unknown index="111" dependencies="56 64 65 66 67 68 69 70 71 78 79 80"/>
      <Unknown index="112" dependencies="53 54 61 62 65 66 67 68 69 70 71 75 76 79 80"/>
    </Outputs>
    <Derivatives>
      <Unknown index="113" dependencies="53 54 55 56 61 62 63 64 65 66 67 68 69 70 71 75 76 77 78 79 80"/>
      <Unknown index="114" dependencies="53 54 55 56 61 62 63 64 65 66 67 68 69 70 71 75 76 77 78 79 80"/>
      <Unknown index="115" dependencies="53 54 55 56 61 62 63 64 65 66 67 68 69 70 71 75 76 77 78 79 80"/>
      <Unknown index="116" dependencies="69"/>
      <Unknown index="117" dependencies="53 54 55 56 61 62 63 64 65 66 67 68 69 70 71 75 76 77 78 79 80"/>
      <Unknown index="118" dependencies="71"/>
      <Unknown index="119" dependencies="53 54 55 56 61 62 63 64 65 66 67 68 69 70 71 75 76 77 78 79 80"/>
      <Unknown index="120" dependencies="65 66 74"/>
      <Unknown index="121" dependencies="65 66 74"/>
      <Unknown index="122" dependencies="67"/>
      <Unknown index="123" dependencies="53 57 61 65 66 67 68 69 70 71 75 79 80"/>
      <Unknown index="124" dependencies="54 58 62 65 66 67 68 69 70 71 76 79 80"/>
      <Unknown index="125" dependencies="55 59 63 65 66 67 68 69 70 71 77 79 80"/>
      <Unknown index="126" dependencies="56 60 64 65 66 67 68 69 70 71 78 79 80"/>
      <Unknown index="127" dependencies="53 54 55 56 61 62 63 64 65 66 67 68 69 70 71 75 76 77 78 79 80"/>
      <Unknown index="128" dependencies="53 54 55 56 61 62 63 64 65 66 67 68 69 70 71 75 76 77 78 79 80"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="65" dependencies="10"/>
      <Unknown index="75" dependencies="10 27"/>
      <Unknown index="76" dependencies="10 27"/>
      <Unknown index="77" dependencies="10 27"/>
      <Unknown index="78" dependencies="10 27"/>
      <Unknown index="81" dependencies="10 49 66"/>
      <Unknown index="82" dependencies="1 2 4 5 6 7 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 30 31 32 33 34 35 36 37 38 39 40 41 42 48 49 53 54 55 56 61 62 63 64 66 67 68 69 70 71 79 80"/>
      <Unknown index="83" dependencies="1 2 4 5 6 7 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 33 34 35 36 37 38 39 40 41 42 48 49 53 54 55 56 61 62 63 64 66 67 68 69 70 71 79 80"/>
      <Unknown index="84" dependencies="1 2 4 5 6 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 33 34 35 36 37 38 40 41 42 48 49 53 61 66 67 68 69 70 71 79 80"/>
      <Unknown index="85" dependencies="1 2 4 5 6 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 33 34 35 36 37 38 40 41 42 48 49 54 62 66 67 68 69 70 71 79 80"/>
      <Unknown index="86" dependencies="1 2 4 5 7 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 33 34 35 36 37 38 40 41 42 48 49 55 63 66 67 68 69 70 71 79 80"/>
      <Unknown index="87" dependencies="1 2 4 5 7 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 33 34 35 36 37 38 40 41 42 48 49 56 64 66 67 68 69 70 71 79 80"/>
      <Unknown index="88" dependencies="1 2 4 5 6 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 33 34 35 36 37 38 39 40 42 48 49 53 61 66 67 68 69 70 71 79 80"/>
      <Unknown index="89" dependencies="1 2 4 5 6 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 33 34 35 36 37 38 39 40 42 48 49 54 62 66 67 68 69 70 71 79 80"/>
      <Unknown index="90" dependencies="1 2 4 5 7 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 33 34 35 36 37 38 39 40 42 48 49 55 63 66 67 68 69 70 71 79 80"/>
      <Unknown index="91" dependencies="1 2 4 5 7 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 33 34 35 36 37 38 39 40 42 48 49 56 64 66 67 68 69 70 71 79 80"/>
      <Unknown index="92" dependencies="2 4 5 11 12 14 15 16 17 18 21 22 23 24 25 26 27 68 69 70 71 79 80"/>
      <Unknown index="93" dependencies="2 4 5 11 12 14 15 16 17 18 21 22 23 24 25 26 27 68 69 70 71 79 80"/>
      <Unknown index="94" dependencies="2 4 5 11 12 14 15 16 17 18 21 22 23 24 25 26 27 68 69 70 71 79 80"/>
      <Unknown index="95" dependencies="2 4 5 11 12 14 15 16 17 18 21 22 23 24 25 26 27 68 69 70 71 79 80"/>
      <Unknown index="96" dependencies="4 10 11 49 53 66 67"/>
      <Unknown index="97" dependencies="4 10 11 49 54 66 67"/>
      <Unknown index="98" dependencies="5 10 12 49 55 66 67"/>
      <Unknown index="99" dependencies="5 10 12 49 56 66 67"/>
      <Unknown index="100" dependencies="4 10 11 27 48 53 66 67"/>
      <Unknown index="101" dependencies="4 10 11 27 48 54 66 67"/>
      <Unknown index="102" dependencies="5 10 12 27 48 55 66 67"/>
      <Unknown index="103" dependencies="5 10 12 27 48 56 66 67"/>
      <Unknown index="104" dependencies="1 2 4 5 6 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 33 34 35 36 37 38 39 40 41 42 43 44 48 49 53 61 66 67 68 69 70 71 79 80"/>
      <Unknown index="105" dependencies="1 2 4 5 6 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 33 34 35 36 37 38 39 40 41 42 43 44 48 49 54 62 66 67 68 69 70 71 79 80"/>
      <Unknown index="106" dependencies="1 2 4 5 7 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 33 34 35 36 37 38 39 40 41 42 43 44 48 49 55 63 66 67 68 69 70 71 79 80"/>
      <Unknown index="107" dependencies="1 2 4 5 7 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 33 34 35 36 37 38 39 40 41 42 43 44 48 49 56 64 66 67 68 69 70 71 79 80"/>
      <Unknown index="108" dependencies="1 2 4 5 6 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 33 34 35 36 37 38 39 40 41 42 48 49 53 61 66 67 68 69 70 71 79 80"/>
      <Unknown index="109" dependencies="1 2 4 5 6 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 33 34 35 36 37 38 39 40 41 42 48 49 54 62 66 67 68 69 70 71 79 80"/>
      <Unknown index="110" dependencies="1 2 4 5 7 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 33 34 35 36 37 38 39 40 41 42 48 49 55 63 66 67 68 69 70 71 79 80"/>
      <Unknown index="111" dependencies="1 2 4 5 7 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 33 34 35 36 37 38 39 40 41 42 48 49 56 64 66 67 68 69 70 71 79 80"/>
      <Unknown index="112" dependencies="1 2 4 5 6 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 53 54 61 62 66 67 68 69 70 71 79 80"/>
      <Unknown index="113" dependencies="1 2 4 5 6 7 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 30 31 32 33 34 35 36 37 38 39 40 41 42 48 49 53 54 55 56 61 62 63 64 66 67 68 69 70 71 79 80"/>
      <Unknown index="114" dependencies="1 2 4 5 6 7 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 33 34 35 36 37 38 39 40 41 42 48 49 53 54 55 56 61 62 63 64 66 67 68 69 70 71 79 80"/>
      <Unknown index="115" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 33 34 35 36 37 38 39 40 41 42 43 44 48 49 53 54 55 56 61 62 63 64 66 67 68 69 70 71 79 80"/>
      <Unknown index="116" dependencies="69"/>
      <Unknown index="117" dependencies="1 2 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 21 22 23 24 25 26 27 33 34 35 36 37 38 39 40 41 42 48 49 53 54 55 56 61 62 63 64 66 67 68 69 70 71 79 80"/>
      <Unknown index="118" dependencies="71"/>
      <Unknown index="119" dependencies="1 2 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 20 21 22 23 24 25 26 27 30 31 32 33 34 35 36 37 38 39 40 41 42 48 49 53 54 55 56 61 62 63 64 66 67 68 69 70 71 79 80"/>
      <Unknown index="120" dependencies="10 66 74"/>
      <Unknown index="121" dependencies="10 66 74"/>
      <Unknown index="122" dependencies="67"/>
      <Unknown index="123" dependencies="1 2 4 5 6 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 28 29 33 34 35 36 37 38 40 41 42 48 49 50 53 57 61 66 67 68 69 70 71 79 80"/>
      <Unknown index="124" dependencies="1 2 4 5 6 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 28 29 33 34 35 36 37 38 40 41 42 48 49 50 54 58 62 66 67 68 69 70 71 79 80"/>
      <Unknown index="125" dependencies="1 2 4 5 7 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 28 29 33 34 35 36 37 38 40 41 42 48 49 50 55 59 63 66 67 68 69 70 71 79 80"/>
      <Unknown index="126" dependencies="1 2 4 5 7 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 28 29 33 34 35 36 37 38 40 41 42 48 49 50 56 60 64 66 67 68 69 70 71 79 80"/>
      <Unknown index="127" dependencies="1 2 4 5 6 7 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 30 31 32 33 34 35 36 37 38 39 40 41 42 48 49 51 53 54 55 56 61 62 63 64 66 67 68 69 70 71 79 80"/>
      <Unknown index="128" dependencies="1 2 4 5 6 7 8 9 10 11 12 14 15 16 17 18 21 22 23 24 25 26 27 33 34 35 36 37 38 39 40 41 42 48 49 51 53 54 55 56 61 62 63 64 66 67 68 69 70 71 79 80"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
