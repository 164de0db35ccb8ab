<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="OcularPlant" guid="{8a47e440-5c19-5ea8-b2d0-da7b21c054a0}" description="Horizontal saccadic eye plant (Martin &amp; Schovanec, section 3): globe with lateral and medial rectus Hill-type musculotendons with muscle mass, driven by pulse-step innervation; the chapter&apos;s 10 states" author="biomech FMU project" version="0.1.0" generationTool="fmi2-export (this repository)" generationDateAndTime="2026-12-15T00:00:00Z" variableNamingConvention="structured">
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
      <Real start="0.06" unit="1" min="0.0" max="1.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="n2" valueReference="1" causality="input" variability="continuous" description="Innervation of the medial rectus (antagonist), used when neural_input = inputs">
      <Real start="0.06" unit="1" min="0.0" max="1.0"/>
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
    <ScalarVariable name="amplitude" valueReference="2" causality="parameter" variability="fixed" description="Saccade amplitude A from the primary position (pulse_step = rule; 0.5 &lt;= |A| &lt;= 45: the plant holds gaze within +-45 deg, the human horizontal range; main sequence tested from 1 to 40 deg); positive abducts">
      <Real start="10.0" unit="deg" min="-45.0" max="45.0"/>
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
      <Real start="0.06" unit="1" min="0.0" max="1.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="step2" valueReference="9" causality="parameter" variability="fixed" description="Medial rectus innervation after the pulse (pulse_step = explicit)">
      <Real start="0.06" unit="1" min="0.0" max="1.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="antagonist_pulse" valueReference="10" causality="parameter" variability="fixed" description="Antagonist innervation during the pulse (pulse_step = explicit; 0: inhibited, Enderle &amp; Zhou 2010)">
      <Real start="0.0" unit="1" min="0.0" max="1.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="burst_half_amplitude" valueReference="11" causality="parameter" variability="fixed" description="Rule: amplitude at which the saccadic burst B(A) = A/(A_half + A) is half saturated (burst neurons, Van Gisbergen et al. 1981); the agonist pulse is s_ag + B (1 - s_ag), the antagonist&apos;s s_ant (1 - B). 25 deg: calibrated to the main sequence">
      <Real start="25.0" unit="deg" min="1.0" max="200.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="slide_fraction" valueReference="12" causality="parameter" variability="fixed" description="Rule: depth of the agonist&apos;s slide below its step at the end of the pulse, a fraction of the pulse&apos;s excess over the step (0: plain pulse-step; the eye then creeps onto the target)">
      <Real start="0.2" unit="1" min="0.0" max="1.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="slide_tau" valueReference="13" causality="parameter" variability="fixed" description="Rule: time constant of the slide&apos;s recovery to the step">
      <Real start="0.01" unit="s" min="0.001" max="0.5"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="J_g" valueReference="14" causality="parameter" variability="fixed" description="Globe inertia J_g (Bahill 1980, Enderle &amp; Zhou 2010: 2.2e-3 N s2/m at r = 11 mm). Bounds 1/10 to 10 times that: a 7.5 g globe of 12 mm radius (2/5 m r^2) is within a factor 2 of it">
      <Real start="4.3069720952886844e-5" unit="gf.s2/deg" min="4.306972095288685e-6" max="0.00043069720952886844"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="B_g" valueReference="15" causality="parameter" variability="fixed" description="Globe viscosity B_g (Bahill 1980: 3.1 N s/m). Bounds 1/100 to 100 times that: the published values differ 10 times (Enderle &amp; Zhou 2010: 0.327 N s/m)">
      <Real start="0.060689152251795095" unit="gf.s/deg" min="0.0006068915225179509" max="6.068915225179509"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="K_g" valueReference="16" causality="parameter" variability="fixed" description="Globe elasticity K_g (Bahill 1980: 25 N/m; Enderle &amp; Zhou 2010: 16.34 N/m). Bounds 1/100 to 100 times Bahill&apos;s">
      <Real start="0.489428647191896" unit="gf/deg" min="0.00489428647191896" max="48.9428647191896"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="F0" valueReference="17" causality="parameter" variability="fixed" description="Maximal active tension of each rectus (UPAT lateral rectus, 1.471 N). Bounds 1/10 to 10 times that (15-1500 gf; at 1/10 no innervation holds the eye 10 deg out)">
      <Real start="150.00025492905328" unit="gf" min="15.000025492905328" max="1500.002549290533"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="M" valueReference="18" causality="parameter" variability="fixed" description="Mass of each rectus M (density 1060 kg/m3 x PCSA (F0 / 0.3 MPa) x l0). Bounds 1/10 to 10 times that (0.025-2.5 g; MRI volumes of the human horizontal recti, about 0.7 cm3 (Clark &amp; Demer 2016), weigh 0.7 g); the muscle-mass mode&apos;s time constant is proportional to M, and below 1/10 the plant gets too stiff for the explicit integrator (initialization would end in its work budget)">
      <Real start="0.21226726133333337" unit="g" min="0.02122672613333334" max="2.1226726133333336"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="B_pm" valueReference="19" causality="parameter" variability="fixed" description="Passive muscle viscosity B_pm (Enderle &amp; Zhou 2010, 0.5 N s/m). Bounds 1/100 to 100 times that (Enderle&apos;s agonist viscosity, 5.6 N s/m, is 11 times it)">
      <Real start="0.009788572943837918" unit="gf.s/deg" min="9.788572943837918e-5" max="0.9788572943837918"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="tau_act" valueReference="20" causality="parameter" variability="fixed" description="Activation time constant tau_1 (rising innervation; calibrated to the main sequence, twice Enderle &amp; Zhou&apos;s 2010 9 ms). Bounds 1/10 to 10 times theirs">
      <Real start="0.009" unit="s" min="0.0009" max="0.09"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="tau_deact" valueReference="21" causality="parameter" variability="fixed" description="Deactivation time constant tau_2 (falling innervation; Enderle &amp; Zhou 2010: 5.4 ms). Bounds 1/10 to 10 times that">
      <Real start="0.0054" unit="s" min="0.00054" max="0.054000000000000006"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="primary_innervation" valueReference="22" causality="parameter" variability="fixed" description="Innervation of both recti at the primary position (chapter: 0.17; normalised, 0 &lt; n &lt; 1)">
      <Real start="0.06" unit="1" min="0.0" max="1.0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="pulse_width_used" valueReference="23" causality="calculatedParameter" variability="fixed" description="Pulse width in use (from the rule, with its mismatch factor, or explicit)">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="pulse_height_used" valueReference="24" causality="calculatedParameter" variability="fixed" description="Agonist pulse height in use">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="step1_used" valueReference="25" causality="calculatedParameter" variability="fixed" description="Lateral rectus step innervation in use">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="step2_used" valueReference="26" causality="calculatedParameter" variability="fixed" description="Medial rectus step innervation in use">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="antagonist_pulse_used" valueReference="27" causality="calculatedParameter" variability="fixed" description="Antagonist innervation during the pulse in use">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="slide_used" valueReference="28" causality="calculatedParameter" variability="fixed" description="Agonist slide in use: its innervation minus its step at the end of the pulse (decays with slide_tau; 0 when explicit)">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="theta" valueReference="29" causality="output" variability="continuous" description="Horizontal eye position theta (abduction positive)">
      <Real unit="deg"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="theta_dot" valueReference="30" causality="output" variability="continuous" description="Eye velocity">
      <Real unit="deg/s"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="F_t1" valueReference="31" causality="output" variability="continuous" description="Lateral rectus tendon force">
      <Real unit="gf"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="F_t2" valueReference="32" causality="output" variability="continuous" description="Medial rectus tendon force">
      <Real unit="gf"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="a1" valueReference="33" causality="output" variability="continuous" description="Lateral rectus activation">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="a2" valueReference="34" causality="output" variability="continuous" description="Medial rectus activation">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="l_m1" valueReference="35" causality="output" variability="continuous" description="Lateral rectus muscle length">
      <Real unit="mm"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="l_m2" valueReference="36" causality="output" variability="continuous" description="Medial rectus muscle length">
      <Real unit="mm"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="v_m1" valueReference="37" causality="output" variability="continuous" description="Lateral rectus lengthening speed">
      <Real unit="mm/s"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="v_m2" valueReference="38" causality="output" variability="continuous" description="Medial rectus lengthening speed">
      <Real unit="mm/s"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="n1_applied" valueReference="39" causality="output" variability="continuous" description="Lateral rectus innervation driving the plant now">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="n2_applied" valueReference="40" causality="output" variability="continuous" description="Medial rectus innervation driving the plant now">
      <Real unit="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies="1"/>
      <Unknown index="43" dependencies="2"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="26" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="27" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="28" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="29" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="30" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="31" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="32" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="33" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="34" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="35" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="36" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="37" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="38" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="39" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="40" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="41" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="42" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
      <Unknown index="43" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
