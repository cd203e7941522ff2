<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="AILCController" guid="{876c59b9-1b5c-8c66-2a77-86a1494be9cd}" description="Adaptive iterative learning controller of Zhang et al. (Actuators 2022), eqs. 10-18, with trial memory carried between runs in a file" author="rigid-flex-ailc contributors" version="0.1.0" generationTool="fmi2-export 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="AILCController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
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
    <ScalarVariable name="kp1" valueReference="0" description="Proportional gain k1p" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" min="1e-12" start="110.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="kp2" valueReference="1" description="Proportional gain k2p" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" min="1e-12" start="80.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="kp3" valueReference="2" description="Proportional gain k3p" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" min="1e-12" start="80.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="kd1" valueReference="3" description="Derivative and learning gain k1d" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" min="1e-12" start="60.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="kd2" valueReference="4" description="Derivative and learning gain k2d" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" min="1e-12" start="40.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="kd3" valueReference="5" description="Derivative and learning gain k3d" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" min="1e-12" start="40.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="gamma1" valueReference="6" description="Observer gain gamma1" causality="parameter" variability="fixed">
      <Real min="1e-12" start="10.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="gamma2" valueReference="7" description="Observer gain gamma2" causality="parameter" variability="fixed">
      <Real min="1e-12" start="6.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="gamma3" valueReference="8" description="Observer gain gamma3" causality="parameter" variability="fixed">
      <Real min="1e-12" start="13.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="tau_bar1" valueReference="9" description="Learning bound tau_bar1" causality="parameter" variability="fixed">
      <Real unit="N.m" min="1e-12" start="18.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="tau_bar2" valueReference="10" description="Learning bound tau_bar2" causality="parameter" variability="fixed">
      <Real unit="N.m" min="1e-12" start="18.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="tau_bar3" valueReference="11" description="Learning bound tau_bar3" causality="parameter" variability="fixed">
      <Real unit="N.m" min="1e-12" start="18.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="learning" valueReference="12" description="true: the AILC law with trial memory; false: the PD baseline, no memory read or written" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="memory_file" valueReference="13" description="Trial memory: read at fmi2ExitInitializationMode, replaced atomically at fmi2Terminate; empty: no memory" causality="parameter" variability="fixed">
      <String start=""/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="allow_other_gains" valueReference="14" description="Accept a memory file recorded with other gains (otherwise an error)" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="forgetting" valueReference="15" description="Forgetting factor lambda on the learned terms (0: the paper's law)" causality="parameter" variability="fixed">
      <Real min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="delta_hat_max" valueReference="16" description="Projection bound on delta_hat (0: no projection, the paper's law)" causality="parameter" variability="fixed">
      <Real unit="N.m" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="q_filter_cutoff" valueReference="17" description="Cutoff of the zero-phase Q-filter on the stored profiles (0: no filter, the paper's law)" causality="parameter" variability="fixed">
      <Real unit="Hz" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="theta1" valueReference="18" description="Measured shoulder angle" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="theta2" valueReference="19" description="Measured elbow angle" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="theta3" valueReference="20" description="Measured base angle" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="dtheta1" valueReference="21" description="Measured shoulder rate" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="dtheta2" valueReference="22" description="Measured elbow rate" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="dtheta3" valueReference="23" description="Measured base rate" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="theta_d1" valueReference="24" description="Desired shoulder angle" causality="input" variability="continuous">
      <Real unit="rad" start="0.1"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="theta_d2" valueReference="25" description="Desired elbow angle" causality="input" variability="continuous">
      <Real unit="rad" start="0.4"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="theta_d3" valueReference="26" description="Desired base angle" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="dtheta_d1" valueReference="27" description="Desired shoulder rate" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="dtheta_d2" valueReference="28" description="Desired elbow rate" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="dtheta_d3" valueReference="29" description="Desired base rate" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="tau1" valueReference="30" description="Command tau01,k (eq. 10)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="tau2" valueReference="31" description="Command tau02,k (eq. 11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="tau3" valueReference="32" description="Command tau03,k (eq. 12)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="tau_ilc1" valueReference="33" description="Learned feedforward tau1,k (eq. 16)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="tau_ilc2" valueReference="34" description="Learned feedforward tau2,k (eq. 17)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="tau_ilc3" valueReference="35" description="Learned feedforward tau3,k (eq. 18)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="delta_hat1" valueReference="36" description="Observer delta_hat1k (eq. 13)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="delta_hat2" valueReference="37" description="Observer delta_hat2k (eq. 14)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="delta_hat3" valueReference="38" description="Observer delta_hat3k (eq. 15)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="e1" valueReference="39" description="Tracking error theta1 - theta_d1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="e2" valueReference="40" description="Tracking error theta2 - theta_d2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="e3" valueReference="41" description="Tracking error theta3 - theta_d3" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="trial" valueReference="42" description="This trial's number k: 1 + trials already in memory" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="gamma_p1" valueReference="43" description="PD-type learning gain: eqs. 16-18 gain the term -gamma_p e (0: the paper's D-type law)" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="gamma_p2" valueReference="44" description="PD-type learning gain: eqs. 16-18 gain the term -gamma_p e (0: the paper's D-type law)" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="gamma_p3" valueReference="45" description="PD-type learning gain: eqs. 16-18 gain the term -gamma_p e (0: the paper's D-type law)" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="reference_rise_time" valueReference="46" description="Reference shaping: &gt; 0 tracks a quintic from the angles of the first communication point to theta_d over this rise time, zero rate and acceleration at both ends (0: theta_d and dtheta_d as given, the paper's task)" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="theta_ref1" valueReference="47" description="Reference tracked by joint 1 (theta_d1 without shaping)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="theta_ref2" valueReference="48" description="Reference tracked by joint 2 (theta_d2 without shaping)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="theta_ref3" valueReference="49" description="Reference tracked by joint 3 (theta_d3 without shaping)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="31" dependencies="19 22 25 28" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="32" dependencies="20 23 26 29" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="33" dependencies="21 24 27 30" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="34" dependencies="19 22 25 28" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="35" dependencies="20 23 26 29" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="36" dependencies="21 24 27 30" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="37" dependencies="22 25 28" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="38" dependencies="23 26 29" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="39" dependencies="24 27 30" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="40" dependencies="19 25" dependenciesKind="dependent dependent"/>
      <Unknown index="41" dependencies="20 26" dependenciesKind="dependent dependent"/>
      <Unknown index="42" dependencies="21 27" dependenciesKind="dependent dependent"/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="48" dependencies="19 25" dependenciesKind="dependent dependent"/>
      <Unknown index="49" dependencies="20 26" dependenciesKind="dependent dependent"/>
      <Unknown index="50" dependencies="21 27" dependenciesKind="dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="31" dependencies="1 4 7 10 13 14 16 17 19 22 25 28 44 47" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="32" dependencies="2 5 8 11 13 14 16 17 20 23 26 29 45 47" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="33" dependencies="3 6 9 12 13 14 16 17 21 24 27 30 46 47" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="34" dependencies="4 10 13 14 16 19 22 25 28 44 47" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="35" dependencies="5 11 13 14 16 20 23 26 29 45 47" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="36" dependencies="6 12 13 14 16 21 24 27 30 46 47" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="37" dependencies="7 13 14 16 17 22 28 47" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="38" dependencies="8 13 14 16 17 23 29 47" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="39" dependencies="9 13 14 16 17 24 30 47" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="40" dependencies="19 25 47" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="41" dependencies="20 26 47" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="42" dependencies="21 27 47" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="43" dependencies="13 14" dependenciesKind="dependent dependent"/>
      <Unknown index="48" dependencies="19 25 47" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="49" dependencies="20 26 47" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="50" dependencies="21 27 47" dependenciesKind="dependent dependent dependent"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
