<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="RigidFlexManipulator3D" guid="{3ddfebb3-56d4-a835-5dcb-4e3fc5a876e0}" description="3D two-link rigid-flexible manipulator (Zhang et al., Actuators 2022): rigid shoulder link, Euler-Bernoulli flexible forearm with assumed modes, rotating base; energy-consistent equations of motion" author="rigid-flex-ailc contributors" version="0.1.0" generationTool="fmi2-export 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="RigidFlexManipulator3D" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <CoSimulation modelIdentifier="RigidFlexManipulator3D" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="kg/m">
      <BaseUnit kg="1" m="-1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m2">
      <BaseUnit kg="1" m="3" s="-2"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Rejected calls, invalid arguments and failed computations"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logFmiCalls" description="Every FMI function call with its arguments"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="10.0" stepSize="0.00025"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="J1" valueReference="0" description="Shoulder joint inertia" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-12" start="0.15"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="J2" valueReference="1" description="Elbow joint inertia" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-12" start="0.02"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="J3" valueReference="2" description="Base inertia about Z" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="1e-12" start="0.2"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="l1" valueReference="3" description="Rigid link length" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-12" start="0.1"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="l2" valueReference="4" description="Flexible link length" causality="parameter" variability="fixed">
      <Real unit="m" min="1e-12" start="0.6"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="m" valueReference="5" description="Elbow joint mass" causality="parameter" variability="fixed">
      <Real unit="kg" min="0.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="rho" valueReference="6" description="Flexible link mass per length" causality="parameter" variability="fixed">
      <Real unit="kg/m" min="1e-12" start="0.2"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="EI" valueReference="7" description="Flexural rigidity of the flexible link" causality="parameter" variability="fixed">
      <Real unit="N.m2" min="1e-12" start="9.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="g" valueReference="8" description="Gravity along -Z" causality="parameter" variability="tunable">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="zeta" valueReference="9" description="Modal damping ratio of the flexible link (each mode at its clamped-free frequency)" causality="parameter" variability="tunable">
      <Real min="0.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="n_modes" valueReference="10" description="Beam resolution: number of clamped-free assumed modes" causality="parameter" variability="fixed">
      <Integer min="1" max="12" start="4"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="saturation" valueReference="11" description="Apply the input saturation of eq. (2) to tau1..3" causality="parameter" variability="tunable">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="tau0_bar" valueReference="12" description="Saturation bound of the commanded torques" causality="parameter" variability="tunable">
      <Real unit="N.m" min="1e-12" start="6.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="theta1_0" valueReference="13" description="Initial shoulder angle" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="theta2_0" valueReference="14" description="Initial elbow angle" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="theta3_0" valueReference="15" description="Initial base angle" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="max_step" valueReference="16" description="Largest integrator sub-step inside a communication step: 0 (the default) is automatic, gauss choosing its stages and sub-steps from the modes and rk4 taking at most 1 ms; otherwise at least 1e-7 s; rk4 always stays below its stability limit. Co-Simulation only: in Model Exchange the master's solver integrates" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" max="0.05" start="0.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="tau1" valueReference="17" description="Commanded shoulder torque tau01" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="tau2" valueReference="18" description="Commanded elbow torque tau02" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="tau3" valueReference="19" description="Commanded base torque tau03" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="d1" valueReference="20" description="Disturbance torque at the shoulder" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="d2" valueReference="21" description="Disturbance torque at the elbow" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="d3" valueReference="22" description="Disturbance torque at the base" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="theta1" valueReference="23" description="Shoulder angle (elevation of the rigid link)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="theta2" valueReference="24" description="Elbow angle (flexible link relative to the rigid link)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="theta3" valueReference="25" description="Base angle about Z" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="dtheta1" valueReference="26" description="Shoulder rate" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="dtheta2" valueReference="27" description="Elbow rate" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="dtheta3" valueReference="28" description="Base rate" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="tau_sat1" valueReference="29" description="Shoulder torque after saturation, d excluded" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="tau_sat2" valueReference="30" description="Elbow torque after saturation, d excluded" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="tau_sat3" valueReference="31" description="Base torque after saturation, d excluded" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="w_tip" valueReference="32" description="Tip deflection w(l2, t)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="w_01" valueReference="33" description="Deflection at 0.1 l2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="w_02" valueReference="34" description="Deflection at 0.2 l2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="w_03" valueReference="35" description="Deflection at 0.3 l2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="w_04" valueReference="36" description="Deflection at 0.4 l2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="w_05" valueReference="37" description="Deflection at 0.5 l2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="w_06" valueReference="38" description="Deflection at 0.6 l2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="w_07" valueReference="39" description="Deflection at 0.7 l2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="w_08" valueReference="40" description="Deflection at 0.8 l2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="w_09" valueReference="41" description="Deflection at 0.9 l2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="w_10" valueReference="42" description="Deflection at l2 (same as w_tip)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="tip_x" valueReference="43" description="Tip position X, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="tip_y" valueReference="44" description="Tip position Y, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="tip_z" valueReference="45" description="Tip position Z, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="energy" valueReference="46" description="Total energy T + U" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="integrator" valueReference="47" description="Time integrator: gauss (Gauss-Legendre collocation, 2 to 4 stages, order 4 to 8, implicit: keeps every mode's amplitude and the energy at any step; stages and sub-steps chosen from the modes) or rk4 (classical Runge-Kutta, explicit: damps modes near its stability limit, sub-steps kept below it). Co-Simulation only: in Model Exchange the master's solver integrates" causality="parameter" variability="fixed">
      <String start="gauss"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="elbow_x" valueReference="48" description="Elbow position X" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="elbow_y" valueReference="49" description="Elbow position Y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="elbow_z" valueReference="50" description="Elbow position Z" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="x_01" valueReference="51" description="Station at 0.1 l2 (that of w_01): X, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="y_01" valueReference="52" description="Station at 0.1 l2 (that of w_01): Y, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="z_01" valueReference="53" description="Station at 0.1 l2 (that of w_01): Z, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="x_02" valueReference="54" description="Station at 0.2 l2 (that of w_02): X, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="y_02" valueReference="55" description="Station at 0.2 l2 (that of w_02): Y, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="z_02" valueReference="56" description="Station at 0.2 l2 (that of w_02): Z, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="x_03" valueReference="57" description="Station at 0.3 l2 (that of w_03): X, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="y_03" valueReference="58" description="Station at 0.3 l2 (that of w_03): Y, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="z_03" valueReference="59" description="Station at 0.3 l2 (that of w_03): Z, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="x_04" valueReference="60" description="Station at 0.4 l2 (that of w_04): X, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="y_04" valueReference="61" description="Station at 0.4 l2 (that of w_04): Y, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="z_04" valueReference="62" description="Station at 0.4 l2 (that of w_04): Z, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="x_05" valueReference="63" description="Station at 0.5 l2 (that of w_05): X, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="y_05" valueReference="64" description="Station at 0.5 l2 (that of w_05): Y, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="z_05" valueReference="65" description="Station at 0.5 l2 (that of w_05): Z, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="x_06" valueReference="66" description="Station at 0.6 l2 (that of w_06): X, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="y_06" valueReference="67" description="Station at 0.6 l2 (that of w_06): Y, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="z_06" valueReference="68" description="Station at 0.6 l2 (that of w_06): Z, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="x_07" valueReference="69" description="Station at 0.7 l2 (that of w_07): X, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="y_07" valueReference="70" description="Station at 0.7 l2 (that of w_07): Y, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="z_07" valueReference="71" description="Station at 0.7 l2 (that of w_07): Z, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="x_08" valueReference="72" description="Station at 0.8 l2 (that of w_08): X, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="y_08" valueReference="73" description="Station at 0.8 l2 (that of w_08): Y, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="z_08" valueReference="74" description="Station at 0.8 l2 (that of w_08): Z, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="x_09" valueReference="75" description="Station at 0.9 l2 (that of w_09): X, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="y_09" valueReference="76" description="Station at 0.9 l2 (that of w_09): Y, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="z_09" valueReference="77" description="Station at 0.9 l2 (that of w_09): Z, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="x_10" valueReference="78" description="Station at 1 l2 (that of w_10): X, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="y_10" valueReference="79" description="Station at 1 l2 (that of w_10): Y, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="z_10" valueReference="80" description="Station at 1 l2 (that of w_10): Z, deflection included" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="eta_01" valueReference="81" description="Modal coordinate 1 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m" nominal="1e-5"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="eta_02" valueReference="82" description="Modal coordinate 2 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m" nominal="1e-5"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="eta_03" valueReference="83" description="Modal coordinate 3 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m" nominal="1e-5"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="eta_04" valueReference="84" description="Modal coordinate 4 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m" nominal="1e-5"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="eta_05" valueReference="85" description="Modal coordinate 5 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m" nominal="1e-5"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="eta_06" valueReference="86" description="Modal coordinate 6 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m" nominal="1e-5"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="eta_07" valueReference="87" description="Modal coordinate 7 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m" nominal="1e-5"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="eta_08" valueReference="88" description="Modal coordinate 8 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m" nominal="1e-5"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="eta_09" valueReference="89" description="Modal coordinate 9 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m" nominal="1e-5"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="eta_10" valueReference="90" description="Modal coordinate 10 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m" nominal="1e-5"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="eta_11" valueReference="91" description="Modal coordinate 11 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m" nominal="1e-5"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="eta_12" valueReference="92" description="Modal coordinate 12 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m" nominal="1e-5"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="deta_01" valueReference="93" description="Modal rate 1 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" nominal="0.001"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="deta_02" valueReference="94" description="Modal rate 2 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" nominal="0.001"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="deta_03" valueReference="95" description="Modal rate 3 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" nominal="0.001"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="deta_04" valueReference="96" description="Modal rate 4 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" nominal="0.001"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="deta_05" valueReference="97" description="Modal rate 5 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" nominal="0.001"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="deta_06" valueReference="98" description="Modal rate 6 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" nominal="0.001"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="deta_07" valueReference="99" description="Modal rate 7 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" nominal="0.001"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="deta_08" valueReference="100" description="Modal rate 8 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" nominal="0.001"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="deta_09" valueReference="101" description="Modal rate 9 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" nominal="0.001"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="deta_10" valueReference="102" description="Modal rate 10 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" nominal="0.001"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable name="deta_11" valueReference="103" description="Modal rate 11 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" nominal="0.001"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable name="deta_12" valueReference="104" description="Modal rate 12 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" nominal="0.001"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable name="der(theta1)" valueReference="105" description="Time derivative of theta1 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="24"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable name="der(theta2)" valueReference="106" description="Time derivative of theta2 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="25"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable name="der(theta3)" valueReference="107" description="Time derivative of theta3 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="26"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable name="der(eta_01)" valueReference="108" description="Time derivative of eta_01 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="82"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable name="der(eta_02)" valueReference="109" description="Time derivative of eta_02 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="83"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable name="der(eta_03)" valueReference="110" description="Time derivative of eta_03 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="84"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable name="der(eta_04)" valueReference="111" description="Time derivative of eta_04 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="85"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable name="der(eta_05)" valueReference="112" description="Time derivative of eta_05 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="86"/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable name="der(eta_06)" valueReference="113" description="Time derivative of eta_06 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="87"/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable name="der(eta_07)" valueReference="114" description="Time derivative of eta_07 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="88"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable name="der(eta_08)" valueReference="115" description="Time derivative of eta_08 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="89"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable name="der(eta_09)" valueReference="116" description="Time derivative of eta_09 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="90"/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable name="der(eta_10)" valueReference="117" description="Time derivative of eta_10 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="91"/>
    </ScalarVariable>
    <!-- index 119 -->
    <ScalarVariable name="der(eta_11)" valueReference="118" description="Time derivative of eta_11 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="92"/>
    </ScalarVariable>
    <!-- index 120 -->
    <ScalarVariable name="der(eta_12)" valueReference="119" description="Time derivative of eta_12 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="93"/>
    </ScalarVariable>
    <!-- index 121 -->
    <ScalarVariable name="der(dtheta1)" valueReference="120" description="Time derivative of dtheta1 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="27"/>
    </ScalarVariable>
    <!-- index 122 -->
    <ScalarVariable name="der(dtheta2)" valueReference="121" description="Time derivative of dtheta2 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="28"/>
    </ScalarVariable>
    <!-- index 123 -->
    <ScalarVariable name="der(dtheta3)" valueReference="122" description="Time derivative of dtheta3 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="29"/>
    </ScalarVariable>
    <!-- index 124 -->
    <ScalarVariable name="der(deta_01)" valueReference="123" description="Time derivative of deta_01 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="94"/>
    </ScalarVariable>
    <!-- index 125 -->
    <ScalarVariable name="der(deta_02)" valueReference="124" description="Time derivative of deta_02 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="95"/>
    </ScalarVariable>
    <!-- index 126 -->
    <ScalarVariable name="der(deta_03)" valueReference="125" description="Time derivative of deta_03 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="96"/>
    </ScalarVariable>
    <!-- index 127 -->
    <ScalarVariable name="der(deta_04)" valueReference="126" description="Time derivative of deta_04 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="97"/>
    </ScalarVariable>
    <!-- index 128 -->
    <ScalarVariable name="der(deta_05)" valueReference="127" description="Time derivative of deta_05 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="98"/>
    </ScalarVariable>
    <!-- index 129 -->
    <ScalarVariable name="der(deta_06)" valueReference="128" description="Time derivative of deta_06 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="99"/>
    </ScalarVariable>
    <!-- index 130 -->
    <ScalarVariable name="der(deta_07)" valueReference="129" description="Time derivative of deta_07 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="100"/>
    </ScalarVariable>
    <!-- index 131 -->
    <ScalarVariable name="der(deta_08)" valueReference="130" description="Time derivative of deta_08 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="101"/>
    </ScalarVariable>
    <!-- index 132 -->
    <ScalarVariable name="der(deta_09)" valueReference="131" description="Time derivative of deta_09 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="102"/>
    </ScalarVariable>
    <!-- index 133 -->
    <ScalarVariable name="der(deta_10)" valueReference="132" description="Time derivative of deta_10 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="103"/>
    </ScalarVariable>
    <!-- index 134 -->
    <ScalarVariable name="der(deta_11)" valueReference="133" description="Time derivative of deta_11 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="104"/>
    </ScalarVariable>
    <!-- index 135 -->
    <ScalarVariable name="der(deta_12)" valueReference="134" description="Time derivative of deta_12 (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="105"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies="18" dependenciesKind="dependent"/>
      <Unknown index="31" dependencies="19" dependenciesKind="dependent"/>
      <Unknown index="32" dependencies="20" dependenciesKind="dependent"/>
      <Unknown index="33" dependencies="82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="34" dependencies="82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="35" dependencies="82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="36" dependencies="82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="37" dependencies="82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="38" dependencies="82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="39" dependencies="82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="40" dependencies="82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="41" dependencies="82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="42" dependencies="82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="43" dependencies="82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="44" dependencies="24 25 26 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="45" dependencies="24 25 26 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="46" dependencies="24 25 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="47" dependencies="24 25 27 28 29 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="49" dependencies="24 26" dependenciesKind="dependent dependent"/>
      <Unknown index="50" dependencies="24 26" dependenciesKind="dependent dependent"/>
      <Unknown index="51" dependencies="24" dependenciesKind="dependent"/>
      <Unknown index="52" dependencies="24 25 26 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="53" dependencies="24 25 26 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="54" dependencies="24 25 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="55" dependencies="24 25 26 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="56" dependencies="24 25 26 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="57" dependencies="24 25 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="58" dependencies="24 25 26 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="59" dependencies="24 25 26 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="60" dependencies="24 25 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="61" dependencies="24 25 26 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="62" dependencies="24 25 26 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="63" dependencies="24 25 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="64" dependencies="24 25 26 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="65" dependencies="24 25 26 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="66" dependencies="24 25 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="67" dependencies="24 25 26 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="68" dependencies="24 25 26 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="69" dependencies="24 25 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="70" dependencies="24 25 26 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="71" dependencies="24 25 26 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="72" dependencies="24 25 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="73" dependencies="24 25 26 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="74" dependencies="24 25 26 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="75" dependencies="24 25 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="76" dependencies="24 25 26 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="77" dependencies="24 25 26 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="78" dependencies="24 25 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="79" dependencies="24 25 26 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="80" dependencies="24 25 26 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="81" dependencies="24 25 82 83 84 85 86 87 88 89 90 91 92 93" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </Outputs>
    <Derivatives>
      <Unknown index="106" dependencies="27" dependenciesKind="dependent"/>
      <Unknown index="107" dependencies="28" dependenciesKind="dependent"/>
      <Unknown index="108" dependencies="29" dependenciesKind="dependent"/>
      <Unknown index="109" dependencies="94" dependenciesKind="dependent"/>
      <Unknown index="110" dependencies="95" dependenciesKind="dependent"/>
      <Unknown index="111" dependencies="96" dependenciesKind="dependent"/>
      <Unknown index="112" dependencies="97" dependenciesKind="dependent"/>
      <Unknown index="113" dependencies="98" dependenciesKind="dependent"/>
      <Unknown index="114" dependencies="99" dependenciesKind="dependent"/>
      <Unknown index="115" dependencies="100" dependenciesKind="dependent"/>
      <Unknown index="116" dependencies="101" dependenciesKind="dependent"/>
      <Unknown index="117" dependencies="102" dependenciesKind="dependent"/>
      <Unknown index="118" dependencies="103" dependenciesKind="dependent"/>
      <Unknown index="119" dependencies="104" dependenciesKind="dependent"/>
      <Unknown index="120" dependencies="105" dependenciesKind="dependent"/>
      <Unknown index="121" dependencies="18 19 21 22 24 25 27 28 29 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="122" dependencies="18 19 21 22 24 25 27 28 29 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="123" dependencies="20 23 24 25 27 28 29 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="124" dependencies="18 19 21 22 24 25 27 28 29 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="125" dependencies="18 19 21 22 24 25 27 28 29 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="126" dependencies="18 19 21 22 24 25 27 28 29 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="127" dependencies="18 19 21 22 24 25 27 28 29 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="128" dependencies="18 19 21 22 24 25 27 28 29 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="129" dependencies="18 19 21 22 24 25 27 28 29 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="130" dependencies="18 19 21 22 24 25 27 28 29 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="131" dependencies="18 19 21 22 24 25 27 28 29 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="132" dependencies="18 19 21 22 24 25 27 28 29 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="133" dependencies="18 19 21 22 24 25 27 28 29 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="134" dependencies="18 19 21 22 24 25 27 28 29 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="135" dependencies="18 19 21 22 24 25 27 28 29 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="24" dependencies="14" dependenciesKind="dependent"/>
      <Unknown index="25" dependencies="15" dependenciesKind="dependent"/>
      <Unknown index="26" dependencies="16" dependenciesKind="dependent"/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies="12 13 18" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="31" dependencies="12 13 19" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="32" dependencies="12 13 20" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies="4 5 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="45" dependencies="4 5 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="46" dependencies="4 5 14 15" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="47" dependencies="4 5 6 7 9 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="49" dependencies="4 14 16" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="50" dependencies="4 14 16" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="51" dependencies="4 14" dependenciesKind="dependent dependent"/>
      <Unknown index="52" dependencies="4 5 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="53" dependencies="4 5 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="54" dependencies="4 5 14 15" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="55" dependencies="4 5 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="56" dependencies="4 5 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="57" dependencies="4 5 14 15" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="58" dependencies="4 5 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="59" dependencies="4 5 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="60" dependencies="4 5 14 15" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="61" dependencies="4 5 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="62" dependencies="4 5 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="63" dependencies="4 5 14 15" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="64" dependencies="4 5 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="65" dependencies="4 5 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="66" dependencies="4 5 14 15" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="67" dependencies="4 5 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="68" dependencies="4 5 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="69" dependencies="4 5 14 15" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="70" dependencies="4 5 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="71" dependencies="4 5 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="72" dependencies="4 5 14 15" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="73" dependencies="4 5 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="74" dependencies="4 5 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="75" dependencies="4 5 14 15" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="76" dependencies="4 5 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="77" dependencies="4 5 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="78" dependencies="4 5 14 15" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="79" dependencies="4 5 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="80" dependencies="4 5 14 15 16" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="81" dependencies="4 5 14 15" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="82" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies=""/>
      <Unknown index="85" dependencies=""/>
      <Unknown index="86" dependencies=""/>
      <Unknown index="87" dependencies=""/>
      <Unknown index="88" dependencies=""/>
      <Unknown index="89" dependencies=""/>
      <Unknown index="90" dependencies=""/>
      <Unknown index="91" dependencies=""/>
      <Unknown index="92" dependencies=""/>
      <Unknown index="93" dependencies=""/>
      <Unknown index="94" dependencies=""/>
      <Unknown index="95" dependencies=""/>
      <Unknown index="96" dependencies=""/>
      <Unknown index="97" dependencies=""/>
      <Unknown index="98" dependencies=""/>
      <Unknown index="99" dependencies=""/>
      <Unknown index="100" dependencies=""/>
      <Unknown index="101" dependencies=""/>
      <Unknown index="102" dependencies=""/>
      <Unknown index="103" dependencies=""/>
      <Unknown index="104" dependencies=""/>
      <Unknown index="105" dependencies=""/>
      <Unknown index="106" dependencies=""/>
      <Unknown index="107" dependencies=""/>
      <Unknown index="108" dependencies=""/>
      <Unknown index="109" dependencies=""/>
      <Unknown index="110" dependencies=""/>
      <Unknown index="111" dependencies=""/>
      <Unknown index="112" dependencies=""/>
      <Unknown index="113" dependencies=""/>
      <Unknown index="114" dependencies=""/>
      <Unknown index="115" dependencies=""/>
      <Unknown index="116" dependencies=""/>
      <Unknown index="117" dependencies=""/>
      <Unknown index="118" dependencies=""/>
      <Unknown index="119" dependencies=""/>
      <Unknown index="120" dependencies=""/>
      <Unknown index="121" dependencies="1 2 4 5 6 7 9 11 12 13 14 15 18 19 21 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="122" dependencies="1 2 4 5 6 7 9 11 12 13 14 15 18 19 21 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="123" dependencies="3 4 5 6 7 12 13 14 15 20 23" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="124" dependencies="1 2 4 5 6 7 9 11 12 13 14 15 18 19 21 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="125" dependencies="1 2 4 5 6 7 9 11 12 13 14 15 18 19 21 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="126" dependencies="1 2 4 5 6 7 9 11 12 13 14 15 18 19 21 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="127" dependencies="1 2 4 5 6 7 9 11 12 13 14 15 18 19 21 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="128" dependencies="1 2 4 5 6 7 9 11 12 13 14 15 18 19 21 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="129" dependencies="1 2 4 5 6 7 9 11 12 13 14 15 18 19 21 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="130" dependencies="1 2 4 5 6 7 9 11 12 13 14 15 18 19 21 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="131" dependencies="1 2 4 5 6 7 9 11 12 13 14 15 18 19 21 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="132" dependencies="1 2 4 5 6 7 9 11 12 13 14 15 18 19 21 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="133" dependencies="1 2 4 5 6 7 9 11 12 13 14 15 18 19 21 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="134" dependencies="1 2 4 5 6 7 9 11 12 13 14 15 18 19 21 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="135" dependencies="1 2 4 5 6 7 9 11 12 13 14 15 18 19 21 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
