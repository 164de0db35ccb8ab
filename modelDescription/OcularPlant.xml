<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="OcularPlant" guid="{c114514c-dd9d-5c8b-96dd-e6f604ec4839}" description="Horizontal saccadic eye plant (Martin &amp; Schovanec, section 3): globe with lateral and medial rectus Hill-type musculotendons with muscle mass, driven by pulse-step innervation; the chapter&apos;s 10 states" author="biomech FMU project" version="0.1.0" generationTool="fmi2-export (this repository)" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="OcularPlant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1"><BaseUnit/></Unit>
    <Unit name="s"><BaseUnit s="1"/><DisplayUnit name="ms" factor="1000.0"/></Unit>
    <Unit name="mm"><BaseUnit m="1" factor="0.001"/></Unit>
    <Unit name="mm/s"><BaseUnit m="1" s="-1" factor="0.001"/></Unit>
    <Unit name="g"><BaseUnit kg="1" factor="0.001"/></Unit>
    <Unit name="deg"><BaseUnit rad="1" factor="0.017453292519943295"/></Unit>
    <Unit name="deg/s"><BaseUnit s="-1" rad="1" factor="0.017453292519943295"/></Unit>
    <Unit name="gf"><BaseUnit kg="1" m="1" s="-2" factor="0.00980665"/></Unit>
    <Unit name="gf/deg"><BaseUnit kg="1" m="1" s="-2" rad="-1" factor="0.5618796561619688"/></Unit>
    <Unit name="gf.s/deg"><BaseUnit kg="1" m="1" s="-1" rad="-1" factor="0.5618796561619688"/></Unit>
    <Unit name="gf.s2/deg"><BaseUnit kg="1" m="1" rad="-1" factor="0.5618796561619688"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Calls of the FMI functions and model events"/>
    <Category name="logStatusWarning" description="Messages that come with fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages that come with fmi2Discard"/>
    <Category name="logStatusError" description="Messages that come with fmi2Error"/>
    <Category name="logStatusFatal" description="Messages that come with fmi2Fatal"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="0.3" tolerance="1e-8" stepSize="0.0001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="n1" valueReference="0" causality="input" variability="continuous" description="Innervation of the lateral rectus (agonist of an abducting saccade), used when neural_input = inputs">
      <Real start="0.17" unit="1" min="0.0" max="1.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="n2" valueReference="1" causality="input" variability="continuous" description="Innervation of the medial rectus (antagonist), used when neural_input = inputs">
      <Real start="0.17" unit="1" min="0.0" max="1.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="neural_input" valueReference="0" causality="parameter" variability="fixed" description="Where the innervations come from (1 = pulse_step, 2 = inputs)">
      <Integer start="1" min="1" max="2"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="pulse_step" valueReference="1" causality="parameter" variability="fixed" description="How the internal pulse-step is set (neural_input = pulse_step) (1 = rule, 2 = explicit)">
      <Integer start="1" min="1" max="2"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="amplitude" valueReference="2" causality="parameter" variability="fixed" description="Saccade amplitude A from the primary position (pulse_step = rule; 0.5 &lt;= |A|; the main sequence holds to about 20 deg); positive abducts">
      <Real start="10.0" unit="deg" min="-30.0" max="30.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="onset" valueReference="3" causality="parameter" variability="fixed" description="Pulse onset time">
      <Real start="0.1" unit="s" min="0.0" max="100.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="pulse_width_factor" valueReference="4" causality="parameter" variability="fixed" description="Pulse-width mismatch: the rule&apos;s width times this (1: matched; Figure 7 glissades)">
      <Real start="1.0" unit="1" min="0.0" max="5.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="pulse_height_factor" valueReference="5" causality="parameter" variability="fixed" description="Pulse-height mismatch: the rule&apos;s height times this (1: matched; the product must stay &lt;= 1)">
      <Real start="1.0" unit="1" min="0.0" max="5.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="pulse_width" valueReference="6" causality="parameter" variability="fixed" description="Pulse width (pulse_step = explicit)">
      <Real start="0.018" unit="s" min="0.0" max="0.5"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="pulse_height" valueReference="7" causality="parameter" variability="fixed" description="Agonist innervation during the pulse (pulse_step = explicit)">
      <Real start="0.8" unit="1" min="0.0" max="1.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="step1" valueReference="8" causality="parameter" variability="fixed" description="Lateral rectus innervation after the pulse (pulse_step = explicit)">
      <Real start="0.17" unit="1" min="0.0" max="1.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="step2" valueReference="9" causality="parameter" variability="fixed" description="Medial rectus innervation after the pulse (pulse_step = explicit)">
      <Real start="0.17" unit="1" min="0.0" max="1.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="antagonist_pulse" valueReference="10" causality="parameter" variability="fixed" description="Antagonist innervation during the pulse (0: inhibited, Enderle &amp; Zhou 2010)">
      <Real start="0.0" unit="1" min="0.0" max="1.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="J_g" valueReference="11" causality="parameter" variability="fixed" description="Globe inertia J_g (Bahill 1980, Enderle &amp; Zhou 2010: 2.2e-3 N s2/m at r = 11 mm). Bounds 1/10 to 10 times that: a 7.5 g globe of 12 mm radius (2/5 m r^2) is within a factor 2 of it">
      <Real start="4.3069720952886844e-5" unit="gf.s2/deg" min="4.306972095288685e-6" max="0.00043069720952886844"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="B_g" valueReference="12" causality="parameter" variability="fixed" description="Globe viscosity B_g (Bahill 1980: 3.1 N s/m). Bounds 1/100 to 100 times that: the published values differ 10 times (Enderle &amp; Zhou 2010: 0.327 N s/m)">
      <Real start="0.060689152251795095" unit="gf.s/deg" min="0.0006068915225179509" max="6.068915225179509"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="K_g" valueReference="13" causality="parameter" variability="fixed" description="Globe elasticity K_g (Bahill 1980: 25 N/m; Enderle &amp; Zhou 2010: 16.34 N/m). Bounds 1/100 to 100 times Bahill&apos;s">
      <Real start="0.489428647191896" unit="gf/deg" min="0.00489428647191896" max="48.9428647191896"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="F0" valueReference="14" causality="parameter" variability="fixed" description="Maximal active tension of each rectus (UPAT lateral rectus, 1.471 N). Bounds 1/10 to 10 times that (15-1500 gf; at 1/10 no innervation holds the eye 10 deg out)">
      <Real start="150.00025492905328" unit="gf" min="15.000025492905328" max="1500.002549290533"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="M" valueReference="15" causality="parameter" variability="fixed" description="Mass of each rectus M (density 1060 kg/m3 x PCSA (F0 / 0.3 MPa) x l0). Bounds 1/10 to 10 times that (0.025-2.5 g; MRI volumes of the human horizontal recti, about 0.7 cm3 (Clark &amp; Demer 2016), weigh 0.7 g); the muscle-mass mode&apos;s time constant is proportional to M, and below 1/10 the plant gets too stiff for the explicit integrator (initialization would end in its work budget)">
      <Real start="0.2545751826666667" unit="g" min="0.025457518266666666" max="2.5457518266666668"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="B_pm" valueReference="16" causality="parameter" variability="fixed" description="Passive muscle viscosity B_pm (Enderle &amp; Zhou 2010, 0.5 N s/m). Bounds 1/100 to 100 times that (Enderle&apos;s agonist viscosity, 5.6 N s/m, is 11 times it)">
      <Real start="0.009788572943837918" unit="gf.s/deg" min="9.788572943837918e-5" max="0.9788572943837918"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="tau_act" valueReference="17" causality="parameter" variability="fixed" description="Activation time constant tau_1 (rising innervation; calibrated to the main sequence, twice Enderle &amp; Zhou&apos;s 2010 9 ms). Bounds 1/10 to 10 times theirs">
      <Real start="0.018" unit="s" min="0.0009" max="0.09"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="tau_deact" valueReference="18" causality="parameter" variability="fixed" description="Deactivation time constant tau_2 (falling innervation; Enderle &amp; Zhou 2010: 5.4 ms). Bounds 1/10 to 10 times that">
      <Real start="0.0054" unit="s" min="0.00054" max="0.054000000000000006"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="primary_innervation" valueReference="19" causality="parameter" variability="fixed" description="Innervation of both recti at the primary position (chapter: 0.17; normalised, 0 &lt; n &lt; 1)">
      <Real start="0.17" unit="1" min="0.0" max="1.0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="pulse_width_used" valueReference="20" causality="calculatedParameter" variability="fixed" description="Pulse width in use (from the rule, with its mismatch factor, or explicit)">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="pulse_height_used" valueReference="21" causality="calculatedParameter" variability="fixed" description="Agonist pulse height in use">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="step1_used" valueReference="22" causality="calculatedParameter" variability="fixed" description="Lateral rectus step innervation in use">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="step2_used" valueReference="23" causality="calculatedParameter" variability="fixed" description="Medial rectus step innervation in use">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="theta" valueReference="24" causality="output" variability="continuous" description="Horizontal eye position theta (abduction positive)">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="theta_dot" valueReference="25" causality="output" variability="continuous" description="Eye velocity">
      <Real unit="deg/s"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="F_t1" valueReference="26" causality="output" variability="continuous" description="Lateral rectus tendon force">
      <Real unit="gf"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="F_t2" valueReference="27" causality="output" variability="continuous" description="Medial rectus tendon force">
      <Real unit="gf"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="a1" valueReference="28" causality="output" variability="continuous" description="Lateral rectus activation">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="a2" valueReference="29" causality="output" variability="continuous" description="Medial rectus activation">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="l_m1" valueReference="30" causality="output" variability="continuous" description="Lateral rectus muscle length">
      <Real unit="mm"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="l_m2" valueReference="31" causality="output" variability="continuous" description="Medial rectus muscle length">
      <Real unit="mm"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="v_m1" valueReference="32" causality="output" variability="continuous" description="Lateral rectus lengthening speed">
      <Real unit="mm/s"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="v_m2" valueReference="33" causality="output" variability="continuous" description="Medial rectus lengthening speed">
      <Real unit="mm/s"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="n1_applied" valueReference="34" causality="output" variability="continuous" description="Lateral rectus innervation driving the plant now">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="n2_applied" valueReference="35" causality="output" variability="continuous" description="Medial rectus innervation driving the plant now">
      <Real unit="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies="1"/>
      <Unknown index="38" dependencies="2"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="23" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="25" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="26" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="27" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="28" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="29" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="30" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="31" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="32" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="33" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="34" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="35" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="36" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="37" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="38" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
