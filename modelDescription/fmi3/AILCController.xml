<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="AILCController" instantiationToken="{876c59b9-1b5c-8c66-2a77-86a1494be9cd}" description="Adaptive iterative learning controller of Zhang et al. (Actuators 2022), eqs. 10-18, with trial memory carried between runs in a file" author="rigid-flex-ailc contributors" version="0.1.0" generationTool="fmi-export 0.1.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="AILCController" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Float64 name="time" valueReference="1000000" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="kp1" valueReference="0" description="Proportional gain k1p" causality="parameter" variability="fixed" unit="N.m/rad" min="1e-12" start="110.0"/>
    <Float64 name="kp2" valueReference="1" description="Proportional gain k2p" causality="parameter" variability="fixed" unit="N.m/rad" min="1e-12" start="80.0"/>
    <Float64 name="kp3" valueReference="2" description="Proportional gain k3p" causality="parameter" variability="fixed" unit="N.m/rad" min="1e-12" start="80.0"/>
    <Float64 name="kd1" valueReference="3" description="Derivative and learning gain k1d" causality="parameter" variability="fixed" unit="N.m.s/rad" min="1e-12" start="60.0"/>
    <Float64 name="kd2" valueReference="4" description="Derivative and learning gain k2d" causality="parameter" variability="fixed" unit="N.m.s/rad" min="1e-12" start="40.0"/>
    <Float64 name="kd3" valueReference="5" description="Derivative and learning gain k3d" causality="parameter" variability="fixed" unit="N.m.s/rad" min="1e-12" start="40.0"/>
    <Float64 name="gamma1" valueReference="6" description="Observer gain gamma1" causality="parameter" variability="fixed" min="1e-12" start="10.0"/>
    <Float64 name="gamma2" valueReference="7" description="Observer gain gamma2" causality="parameter" variability="fixed" min="1e-12" start="6.0"/>
    <Float64 name="gamma3" valueReference="8" description="Observer gain gamma3" causality="parameter" variability="fixed" min="1e-12" start="13.0"/>
    <Float64 name="tau_bar1" valueReference="9" description="Learning bound tau_bar1" causality="parameter" variability="fixed" unit="N.m" min="1e-12" start="18.0"/>
    <Float64 name="tau_bar2" valueReference="10" description="Learning bound tau_bar2" causality="parameter" variability="fixed" unit="N.m" min="1e-12" start="18.0"/>
    <Float64 name="tau_bar3" valueReference="11" description="Learning bound tau_bar3" causality="parameter" variability="fixed" unit="N.m" min="1e-12" start="18.0"/>
    <Boolean name="learning" valueReference="12" description="true: the AILC law with trial memory; false: the PD baseline, no memory read or written" causality="parameter" variability="fixed" start="true"/>
    <String name="memory_file" valueReference="13" description="Trial memory: read at fmi2ExitInitializationMode, replaced atomically at fmi2Terminate; empty: no memory" causality="parameter" variability="fixed">
      <Start value=""/>
    </String>
    <Boolean name="allow_other_gains" valueReference="14" description="Accept a memory file recorded with other gains (otherwise an error)" causality="parameter" variability="fixed" start="false"/>
    <Float64 name="forgetting" valueReference="15" description="Forgetting factor lambda on the learned terms (0: the paper's law)" causality="parameter" variability="fixed" min="0.0" max="1.0" start="0.0"/>
    <Float64 name="delta_hat_max" valueReference="16" description="Projection bound on delta_hat (0: no projection, the paper's law)" causality="parameter" variability="fixed" unit="N.m" min="0.0" start="0.0"/>
    <Float64 name="q_filter_cutoff" valueReference="17" description="Cutoff of the zero-phase Q-filter on the stored profiles (0: no filter, the paper's law)" causality="parameter" variability="fixed" unit="Hz" min="0.0" start="0.0"/>
    <Float64 name="theta1" valueReference="18" description="Measured shoulder angle" causality="input" variability="continuous" unit="rad" start="0.0"/>
    <Float64 name="theta2" valueReference="19" description="Measured elbow angle" causality="input" variability="continuous" unit="rad" start="0.0"/>
    <Float64 name="theta3" valueReference="20" description="Measured base angle" causality="input" variability="continuous" unit="rad" start="0.0"/>
    <Float64 name="dtheta1" valueReference="21" description="Measured shoulder rate" causality="input" variability="continuous" unit="rad/s" start="0.0"/>
    <Float64 name="dtheta2" valueReference="22" description="Measured elbow rate" causality="input" variability="continuous" unit="rad/s" start="0.0"/>
    <Float64 name="dtheta3" valueReference="23" description="Measured base rate" causality="input" variability="continuous" unit="rad/s" start="0.0"/>
    <Float64 name="theta_d1" valueReference="24" description="Desired shoulder angle" causality="input" variability="continuous" unit="rad" start="0.1"/>
    <Float64 name="theta_d2" valueReference="25" description="Desired elbow angle" causality="input" variability="continuous" unit="rad" start="0.4"/>
    <Float64 name="theta_d3" valueReference="26" description="Desired base angle" causality="input" variability="continuous" unit="rad" start="0.0"/>
    <Float64 name="dtheta_d1" valueReference="27" description="Desired shoulder rate" causality="input" variability="continuous" unit="rad/s" start="0.0"/>
    <Float64 name="dtheta_d2" valueReference="28" description="Desired elbow rate" causality="input" variability="continuous" unit="rad/s" start="0.0"/>
    <Float64 name="dtheta_d3" valueReference="29" description="Desired base rate" causality="input" variability="continuous" unit="rad/s" start="0.0"/>
    <Float64 name="tau1" valueReference="30" description="Command tau01,k (eq. 10)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="tau2" valueReference="31" description="Command tau02,k (eq. 11)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="tau3" valueReference="32" description="Command tau03,k (eq. 12)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="tau_ilc1" valueReference="33" description="Learned feedforward tau1,k (eq. 16)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="tau_ilc2" valueReference="34" description="Learned feedforward tau2,k (eq. 17)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="tau_ilc3" valueReference="35" description="Learned feedforward tau3,k (eq. 18)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="delta_hat1" valueReference="36" description="Observer delta_hat1k (eq. 13)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="delta_hat2" valueReference="37" description="Observer delta_hat2k (eq. 14)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="delta_hat3" valueReference="38" description="Observer delta_hat3k (eq. 15)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="e1" valueReference="39" description="Tracking error theta1 - theta_d1" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="e2" valueReference="40" description="Tracking error theta2 - theta_d2" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="e3" valueReference="41" description="Tracking error theta3 - theta_d3" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Int32 name="trial" valueReference="42" description="This trial's number k: 1 + trials already in memory" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="gamma_p1" valueReference="43" description="PD-type learning gain: eqs. 16-18 gain the term -gamma_p e (0: the paper's D-type law)" causality="parameter" variability="fixed" unit="N.m/rad" min="0.0" start="0.0"/>
    <Float64 name="gamma_p2" valueReference="44" description="PD-type learning gain: eqs. 16-18 gain the term -gamma_p e (0: the paper's D-type law)" causality="parameter" variability="fixed" unit="N.m/rad" min="0.0" start="0.0"/>
    <Float64 name="gamma_p3" valueReference="45" description="PD-type learning gain: eqs. 16-18 gain the term -gamma_p e (0: the paper's D-type law)" causality="parameter" variability="fixed" unit="N.m/rad" min="0.0" start="0.0"/>
    <Float64 name="reference_rise_time" valueReference="46" description="Reference shaping: &gt; 0 tracks a quintic from the angles of the first communication point to theta_d over this rise time, zero rate and acceleration at both ends (0: theta_d and dtheta_d as given, the paper's task)" causality="parameter" variability="fixed" unit="s" min="0.0" start="0.0"/>
    <Float64 name="theta_ref1" valueReference="47" description="Reference tracked by joint 1 (theta_d1 without shaping)" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="theta_ref2" valueReference="48" description="Reference tracked by joint 2 (theta_d2 without shaping)" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="theta_ref3" valueReference="49" description="Reference tracked by joint 3 (theta_d3 without shaping)" causality="output" variability="continuous" initial="calculated" unit="rad"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="30" dependencies="18 21 24 27" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="31" dependencies="19 22 25 28" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="32" dependencies="20 23 26 29" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="33" dependencies="18 21 24 27" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="34" dependencies="19 22 25 28" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="35" dependencies="20 23 26 29" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="36" dependencies="21 24 27" dependenciesKind="dependent dependent dependent"/>
    <Output valueReference="37" dependencies="22 25 28" dependenciesKind="dependent dependent dependent"/>
    <Output valueReference="38" dependencies="23 26 29" dependenciesKind="dependent dependent dependent"/>
    <Output valueReference="39" dependencies="18 24" dependenciesKind="dependent dependent"/>
    <Output valueReference="40" dependencies="19 25" dependenciesKind="dependent dependent"/>
    <Output valueReference="41" dependencies="20 26" dependenciesKind="dependent dependent"/>
    <Output valueReference="42" dependencies=""/>
    <Output valueReference="47" dependencies="18 24" dependenciesKind="dependent dependent"/>
    <Output valueReference="48" dependencies="19 25" dependenciesKind="dependent dependent"/>
    <Output valueReference="49" dependencies="20 26" dependenciesKind="dependent dependent"/>
    <InitialUnknown valueReference="30" dependencies="0 3 6 9 12 13 15 16 18 21 24 27 43 46" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="31" dependencies="1 4 7 10 12 13 15 16 19 22 25 28 44 46" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="32" dependencies="2 5 8 11 12 13 15 16 20 23 26 29 45 46" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="33" dependencies="3 9 12 13 15 18 21 24 27 43 46" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="34" dependencies="4 10 12 13 15 19 22 25 28 44 46" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="35" dependencies="5 11 12 13 15 20 23 26 29 45 46" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="36" dependencies="6 12 13 15 16 21 27 46" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="37" dependencies="7 12 13 15 16 22 28 46" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="38" dependencies="8 12 13 15 16 23 29 46" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="39" dependencies="18 24 46" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="40" dependencies="19 25 46" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="41" dependencies="20 26 46" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="42" dependencies="12 13" dependenciesKind="dependent dependent"/>
    <InitialUnknown valueReference="47" dependencies="18 24 46" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="48" dependencies="19 25 46" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="49" dependencies="20 26 46" dependenciesKind="dependent dependent dependent"/>
  </ModelStructure>
</fmiModelDescription>
