<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="RigidFlexManipulator3D" instantiationToken="{3ddfebb3-56d4-a835-5dcb-4e3fc5a876e0}" description="3D two-link rigid-flexible manipulator (Zhang et al., Actuators 2022): rigid shoulder link, Euler-Bernoulli flexible forearm with assumed modes, rotating base; energy-consistent equations of motion" author="rigid-flex-ailc contributors" version="0.1.0" generationTool="fmi-export 0.1.0" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="RigidFlexManipulator3D" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" needsCompletedIntegratorStep="false" providesEvaluateDiscreteStates="false"/>
  <CoSimulation modelIdentifier="RigidFlexManipulator3D" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Float64 name="time" valueReference="1000000" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="J1" valueReference="0" description="Shoulder joint inertia" causality="parameter" variability="fixed" unit="kg.m2" min="1e-12" start="0.15"/>
    <Float64 name="J2" valueReference="1" description="Elbow joint inertia" causality="parameter" variability="fixed" unit="kg.m2" min="1e-12" start="0.02"/>
    <Float64 name="J3" valueReference="2" description="Base inertia about Z" causality="parameter" variability="fixed" unit="kg.m2" min="1e-12" start="0.2"/>
    <Float64 name="l1" valueReference="3" description="Rigid link length" causality="parameter" variability="fixed" unit="m" min="1e-12" start="0.1"/>
    <Float64 name="l2" valueReference="4" description="Flexible link length" causality="parameter" variability="fixed" unit="m" min="1e-12" start="0.6"/>
    <Float64 name="m" valueReference="5" description="Elbow joint mass" causality="parameter" variability="fixed" unit="kg" min="0.0" start="2.0"/>
    <Float64 name="rho" valueReference="6" description="Flexible link mass per length" causality="parameter" variability="fixed" unit="kg/m" min="1e-12" start="0.2"/>
    <Float64 name="EI" valueReference="7" description="Flexural rigidity of the flexible link" causality="parameter" variability="fixed" unit="N.m2" min="1e-12" start="9.0"/>
    <Float64 name="g" valueReference="8" description="Gravity along -Z" causality="parameter" variability="tunable" unit="m/s2" start="0.0"/>
    <Float64 name="zeta" valueReference="9" description="Modal damping ratio of the flexible link (each mode at its clamped-free frequency)" causality="parameter" variability="tunable" min="0.0" max="10.0" start="0.0"/>
    <Int32 name="n_modes" valueReference="10" description="Beam resolution: number of clamped-free assumed modes" causality="parameter" variability="fixed" min="1" max="12" start="4"/>
    <Boolean name="saturation" valueReference="11" description="Apply the input saturation of eq. (2) to tau1..3" causality="parameter" variability="tunable" start="true"/>
    <Float64 name="tau0_bar" valueReference="12" description="Saturation bound of the commanded torques" causality="parameter" variability="tunable" unit="N.m" min="1e-12" start="6.0"/>
    <Float64 name="theta1_0" valueReference="13" description="Initial shoulder angle" causality="parameter" variability="fixed" unit="rad" start="0.0"/>
    <Float64 name="theta2_0" valueReference="14" description="Initial elbow angle" causality="parameter" variability="fixed" unit="rad" start="0.0"/>
    <Float64 name="theta3_0" valueReference="15" description="Initial base angle" causality="parameter" variability="fixed" unit="rad" start="0.0"/>
    <Float64 name="max_step" valueReference="16" description="Largest integrator sub-step inside a communication step: 0 (the default) is automatic, gauss choosing its stages and sub-steps from the modes and rk4 taking at most 1 ms; otherwise at least 1e-7 s; rk4 always stays below its stability limit. Co-Simulation only: in Model Exchange the master's solver integrates" causality="parameter" variability="fixed" unit="s" min="0.0" max="0.05" start="0.0"/>
    <Float64 name="tau1" valueReference="17" description="Commanded shoulder torque tau01" causality="input" variability="continuous" unit="N.m" start="0.0"/>
    <Float64 name="tau2" valueReference="18" description="Commanded elbow torque tau02" causality="input" variability="continuous" unit="N.m" start="0.0"/>
    <Float64 name="tau3" valueReference="19" description="Commanded base torque tau03" causality="input" variability="continuous" unit="N.m" start="0.0"/>
    <Float64 name="d1" valueReference="20" description="Disturbance torque at the shoulder" causality="input" variability="continuous" unit="N.m" start="0.0"/>
    <Float64 name="d2" valueReference="21" description="Disturbance torque at the elbow" causality="input" variability="continuous" unit="N.m" start="0.0"/>
    <Float64 name="d3" valueReference="22" description="Disturbance torque at the base" causality="input" variability="continuous" unit="N.m" start="0.0"/>
    <Float64 name="theta1" valueReference="23" description="Shoulder angle (elevation of the rigid link)" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="theta2" valueReference="24" description="Elbow angle (flexible link relative to the rigid link)" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="theta3" valueReference="25" description="Base angle about Z" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="dtheta1" valueReference="26" description="Shoulder rate" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="dtheta2" valueReference="27" description="Elbow rate" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="dtheta3" valueReference="28" description="Base rate" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="tau_sat1" valueReference="29" description="Shoulder torque after saturation, d excluded" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="tau_sat2" valueReference="30" description="Elbow torque after saturation, d excluded" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="tau_sat3" valueReference="31" description="Base torque after saturation, d excluded" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="w_tip" valueReference="32" description="Tip deflection w(l2, t)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="w_01" valueReference="33" description="Deflection at 0.1 l2" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="w_02" valueReference="34" description="Deflection at 0.2 l2" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="w_03" valueReference="35" description="Deflection at 0.3 l2" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="w_04" valueReference="36" description="Deflection at 0.4 l2" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="w_05" valueReference="37" description="Deflection at 0.5 l2" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="w_06" valueReference="38" description="Deflection at 0.6 l2" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="w_07" valueReference="39" description="Deflection at 0.7 l2" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="w_08" valueReference="40" description="Deflection at 0.8 l2" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="w_09" valueReference="41" description="Deflection at 0.9 l2" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="w_10" valueReference="42" description="Deflection at l2 (same as w_tip)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="tip_x" valueReference="43" description="Tip position X, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="tip_y" valueReference="44" description="Tip position Y, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="tip_z" valueReference="45" description="Tip position Z, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="energy" valueReference="46" description="Total energy T + U" causality="output" variability="continuous" initial="calculated" unit="J"/>
    <String name="integrator" valueReference="47" description="Time integrator: gauss (Gauss-Legendre collocation, 2 to 4 stages, order 4 to 8, implicit: keeps every mode's amplitude and the energy at any step; stages and sub-steps chosen from the modes) or rk4 (classical Runge-Kutta, explicit: damps modes near its stability limit, sub-steps kept below it). Co-Simulation only: in Model Exchange the master's solver integrates" causality="parameter" variability="fixed">
      <Start value="gauss"/>
    </String>
    <Float64 name="elbow_x" valueReference="48" description="Elbow position X" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="elbow_y" valueReference="49" description="Elbow position Y" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="elbow_z" valueReference="50" description="Elbow position Z" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="x_01" valueReference="51" description="Station at 0.1 l2 (that of w_01): X, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="y_01" valueReference="52" description="Station at 0.1 l2 (that of w_01): Y, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="z_01" valueReference="53" description="Station at 0.1 l2 (that of w_01): Z, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="x_02" valueReference="54" description="Station at 0.2 l2 (that of w_02): X, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="y_02" valueReference="55" description="Station at 0.2 l2 (that of w_02): Y, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="z_02" valueReference="56" description="Station at 0.2 l2 (that of w_02): Z, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="x_03" valueReference="57" description="Station at 0.3 l2 (that of w_03): X, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="y_03" valueReference="58" description="Station at 0.3 l2 (that of w_03): Y, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="z_03" valueReference="59" description="Station at 0.3 l2 (that of w_03): Z, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="x_04" valueReference="60" description="Station at 0.4 l2 (that of w_04): X, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="y_04" valueReference="61" description="Station at 0.4 l2 (that of w_04): Y, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="z_04" valueReference="62" description="Station at 0.4 l2 (that of w_04): Z, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="x_05" valueReference="63" description="Station at 0.5 l2 (that of w_05): X, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="y_05" valueReference="64" description="Station at 0.5 l2 (that of w_05): Y, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="z_05" valueReference="65" description="Station at 0.5 l2 (that of w_05): Z, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="x_06" valueReference="66" description="Station at 0.6 l2 (that of w_06): X, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="y_06" valueReference="67" description="Station at 0.6 l2 (that of w_06): Y, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="z_06" valueReference="68" description="Station at 0.6 l2 (that of w_06): Z, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="x_07" valueReference="69" description="Station at 0.7 l2 (that of w_07): X, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="y_07" valueReference="70" description="Station at 0.7 l2 (that of w_07): Y, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="z_07" valueReference="71" description="Station at 0.7 l2 (that of w_07): Z, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="x_08" valueReference="72" description="Station at 0.8 l2 (that of w_08): X, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="y_08" valueReference="73" description="Station at 0.8 l2 (that of w_08): Y, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="z_08" valueReference="74" description="Station at 0.8 l2 (that of w_08): Z, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="x_09" valueReference="75" description="Station at 0.9 l2 (that of w_09): X, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="y_09" valueReference="76" description="Station at 0.9 l2 (that of w_09): Y, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="z_09" valueReference="77" description="Station at 0.9 l2 (that of w_09): Z, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="x_10" valueReference="78" description="Station at 1 l2 (that of w_10): X, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="y_10" valueReference="79" description="Station at 1 l2 (that of w_10): Y, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="z_10" valueReference="80" description="Station at 1 l2 (that of w_10): Z, deflection included" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="eta_01" valueReference="81" description="Modal coordinate 1 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated" unit="m" nominal="1e-5"/>
    <Float64 name="eta_02" valueReference="82" description="Modal coordinate 2 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated" unit="m" nominal="1e-5"/>
    <Float64 name="eta_03" valueReference="83" description="Modal coordinate 3 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated" unit="m" nominal="1e-5"/>
    <Float64 name="eta_04" valueReference="84" description="Modal coordinate 4 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated" unit="m" nominal="1e-5"/>
    <Float64 name="eta_05" valueReference="85" description="Modal coordinate 5 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated" unit="m" nominal="1e-5"/>
    <Float64 name="eta_06" valueReference="86" description="Modal coordinate 6 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated" unit="m" nominal="1e-5"/>
    <Float64 name="eta_07" valueReference="87" description="Modal coordinate 7 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated" unit="m" nominal="1e-5"/>
    <Float64 name="eta_08" valueReference="88" description="Modal coordinate 8 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated" unit="m" nominal="1e-5"/>
    <Float64 name="eta_09" valueReference="89" description="Modal coordinate 9 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated" unit="m" nominal="1e-5"/>
    <Float64 name="eta_10" valueReference="90" description="Modal coordinate 10 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated" unit="m" nominal="1e-5"/>
    <Float64 name="eta_11" valueReference="91" description="Modal coordinate 11 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated" unit="m" nominal="1e-5"/>
    <Float64 name="eta_12" valueReference="92" description="Modal coordinate 12 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated" unit="m" nominal="1e-5"/>
    <Float64 name="deta_01" valueReference="93" description="Modal rate 1 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated" unit="m/s" nominal="0.001"/>
    <Float64 name="deta_02" valueReference="94" description="Modal rate 2 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated" unit="m/s" nominal="0.001"/>
    <Float64 name="deta_03" valueReference="95" description="Modal rate 3 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated" unit="m/s" nominal="0.001"/>
    <Float64 name="deta_04" valueReference="96" description="Modal rate 4 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated" unit="m/s" nominal="0.001"/>
    <Float64 name="deta_05" valueReference="97" description="Modal rate 5 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated" unit="m/s" nominal="0.001"/>
    <Float64 name="deta_06" valueReference="98" description="Modal rate 6 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated" unit="m/s" nominal="0.001"/>
    <Float64 name="deta_07" valueReference="99" description="Modal rate 7 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated" unit="m/s" nominal="0.001"/>
    <Float64 name="deta_08" valueReference="100" description="Modal rate 8 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated" unit="m/s" nominal="0.001"/>
    <Float64 name="deta_09" valueReference="101" description="Modal rate 9 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated" unit="m/s" nominal="0.001"/>
    <Float64 name="deta_10" valueReference="102" description="Modal rate 10 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated" unit="m/s" nominal="0.001"/>
    <Float64 name="deta_11" valueReference="103" description="Modal rate 11 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated" unit="m/s" nominal="0.001"/>
    <Float64 name="deta_12" valueReference="104" description="Modal rate 12 of the flexible link (0 beyond n_modes)" causality="local" variability="continuous" initial="calculated" unit="m/s" nominal="0.001"/>
    <Float64 name="der(theta1)" valueReference="105" description="Time derivative of theta1 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="rad/s" derivative="23"/>
    <Float64 name="der(theta2)" valueReference="106" description="Time derivative of theta2 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="rad/s" derivative="24"/>
    <Float64 name="der(theta3)" valueReference="107" description="Time derivative of theta3 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="rad/s" derivative="25"/>
    <Float64 name="der(eta_01)" valueReference="108" description="Time derivative of eta_01 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="m/s" derivative="81"/>
    <Float64 name="der(eta_02)" valueReference="109" description="Time derivative of eta_02 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="m/s" derivative="82"/>
    <Float64 name="der(eta_03)" valueReference="110" description="Time derivative of eta_03 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="m/s" derivative="83"/>
    <Float64 name="der(eta_04)" valueReference="111" description="Time derivative of eta_04 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="m/s" derivative="84"/>
    <Float64 name="der(eta_05)" valueReference="112" description="Time derivative of eta_05 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="m/s" derivative="85"/>
    <Float64 name="der(eta_06)" valueReference="113" description="Time derivative of eta_06 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="m/s" derivative="86"/>
    <Float64 name="der(eta_07)" valueReference="114" description="Time derivative of eta_07 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="m/s" derivative="87"/>
    <Float64 name="der(eta_08)" valueReference="115" description="Time derivative of eta_08 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="m/s" derivative="88"/>
    <Float64 name="der(eta_09)" valueReference="116" description="Time derivative of eta_09 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="m/s" derivative="89"/>
    <Float64 name="der(eta_10)" valueReference="117" description="Time derivative of eta_10 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="m/s" derivative="90"/>
    <Float64 name="der(eta_11)" valueReference="118" description="Time derivative of eta_11 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="m/s" derivative="91"/>
    <Float64 name="der(eta_12)" valueReference="119" description="Time derivative of eta_12 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="m/s" derivative="92"/>
    <Float64 name="der(dtheta1)" valueReference="120" description="Time derivative of dtheta1 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="rad/s2" derivative="26"/>
    <Float64 name="der(dtheta2)" valueReference="121" description="Time derivative of dtheta2 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="rad/s2" derivative="27"/>
    <Float64 name="der(dtheta3)" valueReference="122" description="Time derivative of dtheta3 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="rad/s2" derivative="28"/>
    <Float64 name="der(deta_01)" valueReference="123" description="Time derivative of deta_01 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="93"/>
    <Float64 name="der(deta_02)" valueReference="124" description="Time derivative of deta_02 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="94"/>
    <Float64 name="der(deta_03)" valueReference="125" description="Time derivative of deta_03 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="95"/>
    <Float64 name="der(deta_04)" valueReference="126" description="Time derivative of deta_04 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="96"/>
    <Float64 name="der(deta_05)" valueReference="127" description="Time derivative of deta_05 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="97"/>
    <Float64 name="der(deta_06)" valueReference="128" description="Time derivative of deta_06 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="98"/>
    <Float64 name="der(deta_07)" valueReference="129" description="Time derivative of deta_07 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="99"/>
    <Float64 name="der(deta_08)" valueReference="130" description="Time derivative of deta_08 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="100"/>
    <Float64 name="der(deta_09)" valueReference="131" description="Time derivative of deta_09 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="101"/>
    <Float64 name="der(deta_10)" valueReference="132" description="Time derivative of deta_10 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="102"/>
    <Float64 name="der(deta_11)" valueReference="133" description="Time derivative of deta_11 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="103"/>
    <Float64 name="der(deta_12)" valueReference="134" description="Time derivative of deta_12 (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="104"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="23" dependencies=""/>
    <Output valueReference="24" dependencies=""/>
    <Output valueReference="25" dependencies=""/>
    <Output valueReference="26" dependencies=""/>
    <Output valueReference="27" dependencies=""/>
    <Output valueReference="28" dependencies=""/>
    <Output valueReference="29" dependencies="17" dependenciesKind="dependent"/>
    <Output valueReference="30" dependencies="18" dependenciesKind="dependent"/>
    <Output valueReference="31" dependencies="19" dependenciesKind="dependent"/>
    <Output valueReference="32" dependencies="81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="33" dependencies="81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="34" dependencies="81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="35" dependencies="81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="36" dependencies="81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="37" dependencies="81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="38" dependencies="81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="39" dependencies="81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="40" dependencies="81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="41" dependencies="81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="42" dependencies="81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="43" dependencies="23 24 25 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="44" dependencies="23 24 25 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="45" dependencies="23 24 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="46" dependencies="23 24 26 27 28 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="48" dependencies="23 25" dependenciesKind="dependent dependent"/>
    <Output valueReference="49" dependencies="23 25" dependenciesKind="dependent dependent"/>
    <Output valueReference="50" dependencies="23" dependenciesKind="dependent"/>
    <Output valueReference="51" dependencies="23 24 25 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="52" dependencies="23 24 25 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="53" dependencies="23 24 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="54" dependencies="23 24 25 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="55" dependencies="23 24 25 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="56" dependencies="23 24 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="57" dependencies="23 24 25 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="58" dependencies="23 24 25 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="59" dependencies="23 24 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="60" dependencies="23 24 25 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="61" dependencies="23 24 25 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="62" dependencies="23 24 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="63" dependencies="23 24 25 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="64" dependencies="23 24 25 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="65" dependencies="23 24 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="66" dependencies="23 24 25 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="67" dependencies="23 24 25 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="68" dependencies="23 24 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="69" dependencies="23 24 25 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="70" dependencies="23 24 25 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="71" dependencies="23 24 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="72" dependencies="23 24 25 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="73" dependencies="23 24 25 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="74" dependencies="23 24 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="75" dependencies="23 24 25 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="76" dependencies="23 24 25 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="77" dependencies="23 24 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="78" dependencies="23 24 25 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="79" dependencies="23 24 25 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="80" dependencies="23 24 81 82 83 84 85 86 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="105" dependencies="26" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="106" dependencies="27" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="107" dependencies="28" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="108" dependencies="93" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="109" dependencies="94" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="110" dependencies="95" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="111" dependencies="96" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="112" dependencies="97" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="113" dependencies="98" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="114" dependencies="99" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="115" dependencies="100" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="116" dependencies="101" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="117" dependencies="102" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="118" dependencies="103" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="119" dependencies="104" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="120" dependencies="17 18 20 21 23 24 26 27 28 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="121" dependencies="17 18 20 21 23 24 26 27 28 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="122" dependencies="19 22 23 24 26 27 28 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="123" dependencies="17 18 20 21 23 24 26 27 28 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="124" dependencies="17 18 20 21 23 24 26 27 28 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="125" dependencies="17 18 20 21 23 24 26 27 28 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="126" dependencies="17 18 20 21 23 24 26 27 28 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="127" dependencies="17 18 20 21 23 24 26 27 28 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="128" dependencies="17 18 20 21 23 24 26 27 28 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="129" dependencies="17 18 20 21 23 24 26 27 28 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="130" dependencies="17 18 20 21 23 24 26 27 28 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="131" dependencies="17 18 20 21 23 24 26 27 28 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="132" dependencies="17 18 20 21 23 24 26 27 28 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="133" dependencies="17 18 20 21 23 24 26 27 28 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="134" dependencies="17 18 20 21 23 24 26 27 28 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="23" dependencies="13" dependenciesKind="dependent"/>
    <InitialUnknown valueReference="24" dependencies="14" dependenciesKind="dependent"/>
    <InitialUnknown valueReference="25" dependencies="15" dependenciesKind="dependent"/>
    <InitialUnknown valueReference="26" dependencies=""/>
    <InitialUnknown valueReference="27" dependencies=""/>
    <InitialUnknown valueReference="28" dependencies=""/>
    <InitialUnknown valueReference="29" dependencies="11 12 17" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="30" dependencies="11 12 18" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="31" dependencies="11 12 19" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="32" dependencies=""/>
    <InitialUnknown valueReference="33" dependencies=""/>
    <InitialUnknown valueReference="34" dependencies=""/>
    <InitialUnknown valueReference="35" dependencies=""/>
    <InitialUnknown valueReference="36" dependencies=""/>
    <InitialUnknown valueReference="37" dependencies=""/>
    <InitialUnknown valueReference="38" dependencies=""/>
    <InitialUnknown valueReference="39" dependencies=""/>
    <InitialUnknown valueReference="40" dependencies=""/>
    <InitialUnknown valueReference="41" dependencies=""/>
    <InitialUnknown valueReference="42" dependencies=""/>
    <InitialUnknown valueReference="43" dependencies="3 4 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="44" dependencies="3 4 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="45" dependencies="3 4 13 14" dependenciesKind="dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="46" dependencies="3 4 5 6 8 13 14" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="48" dependencies="3 13 15" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="49" dependencies="3 13 15" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="50" dependencies="3 13" dependenciesKind="dependent dependent"/>
    <InitialUnknown valueReference="51" dependencies="3 4 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="52" dependencies="3 4 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="53" dependencies="3 4 13 14" dependenciesKind="dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="54" dependencies="3 4 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="55" dependencies="3 4 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="56" dependencies="3 4 13 14" dependenciesKind="dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="57" dependencies="3 4 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="58" dependencies="3 4 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="59" dependencies="3 4 13 14" dependenciesKind="dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="60" dependencies="3 4 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="61" dependencies="3 4 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="62" dependencies="3 4 13 14" dependenciesKind="dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="63" dependencies="3 4 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="64" dependencies="3 4 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="65" dependencies="3 4 13 14" dependenciesKind="dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="66" dependencies="3 4 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="67" dependencies="3 4 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="68" dependencies="3 4 13 14" dependenciesKind="dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="69" dependencies="3 4 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="70" dependencies="3 4 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="71" dependencies="3 4 13 14" dependenciesKind="dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="72" dependencies="3 4 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="73" dependencies="3 4 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="74" dependencies="3 4 13 14" dependenciesKind="dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="75" dependencies="3 4 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="76" dependencies="3 4 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="77" dependencies="3 4 13 14" dependenciesKind="dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="78" dependencies="3 4 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="79" dependencies="3 4 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="80" dependencies="3 4 13 14" dependenciesKind="dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="81" dependencies=""/>
    <InitialUnknown valueReference="82" dependencies=""/>
    <InitialUnknown valueReference="83" dependencies=""/>
    <InitialUnknown valueReference="84" dependencies=""/>
    <InitialUnknown valueReference="85" dependencies=""/>
    <InitialUnknown valueReference="86" dependencies=""/>
    <InitialUnknown valueReference="87" dependencies=""/>
    <InitialUnknown valueReference="88" dependencies=""/>
    <InitialUnknown valueReference="89" dependencies=""/>
    <InitialUnknown valueReference="90" dependencies=""/>
    <InitialUnknown valueReference="91" dependencies=""/>
    <InitialUnknown valueReference="92" dependencies=""/>
    <InitialUnknown valueReference="93" dependencies=""/>
    <InitialUnknown valueReference="94" dependencies=""/>
    <InitialUnknown valueReference="95" dependencies=""/>
    <InitialUnknown valueReference="96" dependencies=""/>
    <InitialUnknown valueReference="97" dependencies=""/>
    <InitialUnknown valueReference="98" dependencies=""/>
    <InitialUnknown valueReference="99" dependencies=""/>
    <InitialUnknown valueReference="100" dependencies=""/>
    <InitialUnknown valueReference="101" dependencies=""/>
    <InitialUnknown valueReference="102" dependencies=""/>
    <InitialUnknown valueReference="103" dependencies=""/>
    <InitialUnknown valueReference="104" dependencies=""/>
    <InitialUnknown valueReference="105" dependencies=""/>
    <InitialUnknown valueReference="106" dependencies=""/>
    <InitialUnknown valueReference="107" dependencies=""/>
    <InitialUnknown valueReference="108" dependencies=""/>
    <InitialUnknown valueReference="109" dependencies=""/>
    <InitialUnknown valueReference="110" dependencies=""/>
    <InitialUnknown valueReference="111" dependencies=""/>
    <InitialUnknown valueReference="112" dependencies=""/>
    <InitialUnknown valueReference="113" dependencies=""/>
    <InitialUnknown valueReference="114" dependencies=""/>
    <InitialUnknown valueReference="115" dependencies=""/>
    <InitialUnknown valueReference="116" dependencies=""/>
    <InitialUnknown valueReference="117" dependencies=""/>
    <InitialUnknown valueReference="118" dependencies=""/>
    <InitialUnknown valueReference="119" dependencies=""/>
    <InitialUnknown valueReference="120" dependencies="0 1 3 4 5 6 8 10 11 12 13 14 17 18 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="121" dependencies="0 1 3 4 5 6 8 10 11 12 13 14 17 18 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="122" dependencies="2 3 4 5 6 11 12 13 14 19 22" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="123" dependencies="0 1 3 4 5 6 8 10 11 12 13 14 17 18 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="124" dependencies="0 1 3 4 5 6 8 10 11 12 13 14 17 18 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="125" dependencies="0 1 3 4 5 6 8 10 11 12 13 14 17 18 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="126" dependencies="0 1 3 4 5 6 8 10 11 12 13 14 17 18 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="127" dependencies="0 1 3 4 5 6 8 10 11 12 13 14 17 18 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="128" dependencies="0 1 3 4 5 6 8 10 11 12 13 14 17 18 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="129" dependencies="0 1 3 4 5 6 8 10 11 12 13 14 17 18 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="130" dependencies="0 1 3 4 5 6 8 10 11 12 13 14 17 18 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="131" dependencies="0 1 3 4 5 6 8 10 11 12 13 14 17 18 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="132" dependencies="0 1 3 4 5 6 8 10 11 12 13 14 17 18 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="133" dependencies="0 1 3 4 5 6 8 10 11 12 13 14 17 18 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="134" dependencies="0 1 3 4 5 6 8 10 11 12 13 14 17 18 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
  </ModelStructure>
</fmiModelDescription>
