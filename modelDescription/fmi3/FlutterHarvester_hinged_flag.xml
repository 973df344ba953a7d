<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="FlutterHarvester_hinged_flag" instantiationToken="{15e6e003-ace9-da86-2129-4b3ed15e865f}" description="Piezoelectric flutter energy harvester: nonlinear ANCF beam + 3D UVLM + piezo circuit; start values: preset hinged_flag" generationTool="flutter_harvester 0.1.0 (cargo xtask codegen)" version="0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="flutter_harvester_hinged_flag" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
      <DisplayUnit name="um" factor="1000000"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m2/s">
      <BaseUnit m="2" s="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="GPa" factor="1e-9"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="mN" factor="1000"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="mJ" factor="1000"/>
      <DisplayUnit name="uJ" factor="1000000"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
      <DisplayUnit name="uW" factor="1000000"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="A">
      <BaseUnit A="1"/>
      <DisplayUnit name="uA" factor="1000000"/>
    </Unit>
    <Unit name="F">
      <BaseUnit kg="-1" m="-2" s="4" A="2"/>
      <DisplayUnit name="nF" factor="1e9"/>
      <DisplayUnit name="uF" factor="1000000"/>
    </Unit>
    <Unit name="Ohm">
      <BaseUnit kg="1" m="2" s="-3" A="-2"/>
      <DisplayUnit name="kOhm" factor="0.001"/>
      <DisplayUnit name="MOhm" factor="1e-6"/>
    </Unit>
    <Unit name="V/m">
      <BaseUnit kg="1" m="1" s="-3" A="-1"/>
    </Unit>
    <Unit name="K">
      <BaseUnit K="1"/>
    </Unit>
    <Unit name="F/m">
      <BaseUnit kg="-1" m="-3" s="4" A="2"/>
      <DisplayUnit name="pF/m" factor="1e12"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="EndCondition" description="boundary condition at one end of the beam">
      <Item name="clamped" value="1" description="position and slope fixed"/>
      <Item name="pinned" value="2" description="position fixed, slope free"/>
      <Item name="free" value="3" description="nothing prescribed"/>
    </EnumerationType>
    <EnumerationType name="SpanwiseSpacing" description="spanwise distribution of the vortex lattice&apos;s panel edges">
      <Item name="uniform" value="1" description="equal panel widths (the paper&apos;s)"/>
      <Item name="cosine" value="2" description="cosine spacing, finer at the tips"/>
    </EnumerationType>
    <EnumerationType name="Curvature" description="bending curvature measure of the ANCF element">
      <Item name="paper" value="1" description="kappa = n^T r_xx (the paper&apos;s, exact for |r_x| = 1)"/>
      <Item name="exact" value="2" description="kappa = (r_x x r_xx) / |r_x|^3"/>
    </EnumerationType>
    <EnumerationType name="DampingModel" description="how the Rayleigh damping C = alpha M + beta K is given">
      <Item name="rayleigh" value="1" description="alpha and beta given directly (damping.alpha, damping.beta)"/>
      <Item name="modal_ratio" value="2" description="alpha, beta from equal damping ratios of modes 1 and 2 (damping.zeta, Eq. 14)"/>
    </EnumerationType>
    <EnumerationType name="CircuitKind" description="the internal circuit across the patch (when circuit.external is false)">
      <Item name="resistive" value="1" description="the load R (input load_resistance) in parallel with circuit.internal_resistance (Eq. 13)"/>
      <Item name="rectifier" value="2" description="a full-bridge rectifier (diode.*) charging storage.capacitance with load.* across it, solved monolithically with the beam"/>
    </EnumerationType>
    <EnumerationType name="LoadKind" description="what loads the storage capacitor">
      <Item name="resistive" value="1" description="load.resistance across the storage"/>
      <Item name="threshold" value="2" description="load.on_resistance, connected above load.v_on and disconnected below load.v_off (an undervoltage lockout)"/>
    </EnumerationType>
    <EnumerationType name="PhysicsModel" description="which model of the harvester runs behind the same interface">
      <Item name="full" value="1" description="the coupled model: ANCF beam, vortex lattice, patch and circuit"/>
      <Item name="reduced" value="2" description="the reduced-order model identified from the paper preset (one flutter mode, the same patch and circuit); it represents the inputs, circuit.* and solver.* only"/>
    </EnumerationType>
    <EnumerationType name="SkinFriction" description="viscous skin-friction drag on both faces of the plate, the local flat-plate law at each station">
      <Item name="off" value="1" description="no viscous drag (the paper&apos;s inviscid model)"/>
      <Item name="laminar" value="2" description="Blasius, c_f = 0.664 Re_s^-1/2"/>
      <Item name="turbulent" value="3" description="power law, c_f = 0.0592 Re_s^-1/5"/>
      <Item name="transition" value="4" description="laminar below aero.transition_reynolds, turbulent above"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="events: initialization, steps landed, state save/restore, reset"/>
    <Category name="logStatusWarning" description="warnings"/>
    <Category name="logStatusDiscard" description="fmi3Discard: the physics cannot go on (message says why)"/>
    <Category name="logStatusError" description="fmi3Error: illegal calls and invalid values (always logged)"/>
    <Category name="logStatusFatal" description="fmi3Fatal: internal errors (always logged)"/>
    <Category name="logCalls" description="every fmi3 function call"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="0.5" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="1000000" description="simulation time: the current communication point" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="flow_speed" valueReference="0" description="flow speed U along +x (start: fluid.flow_speed, Table 3 / Fig. 9)" causality="input" variability="continuous" unit="m/s" min="0" max="100" start="15"/>
    <Float64 name="load_resistance" valueReference="1" description="load resistance R across the patch (start: Table 2, 1 MOhm); unused with the Norton port (circuit.external)" causality="input" variability="continuous" unit="Ohm" displayUnit="MOhm" min="0.001" max="1e15" start="1000000" nominal="1000000"/>
    <Float64 name="terminal_voltage" valueReference="2" description="Norton port (circuit.external): terminal voltage V imposed by the external circuit, held over the communication step; drives the electric force on the beam" causality="input" variability="continuous" unit="V" min="-10000" max="10000" start="0"/>
    <Float64 name="tip_displacement" valueReference="10" description="transverse (z) displacement of the beam tip" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm" nominal="0.01"/>
    <Float64 name="tip_velocity" valueReference="11" description="transverse (z) velocity of the beam tip" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="voltage" valueReference="12" description="voltage across the patch electrodes (the held terminal_voltage with the Norton port)" causality="output" variability="continuous" initial="calculated" unit="V"/>
    <Float64 name="current" valueReference="13" description="current through the load R; with the Norton port (circuit.external) the source_current; with circuit.kind = rectifier the current into the bridge" causality="output" variability="continuous" initial="calculated" unit="A" displayUnit="uA" nominal="1e-5"/>
    <Float64 name="power" valueReference="14" description="electric power delivered to the load, by the Norton source to the circuit, or into the rectifier&apos;s bridge (voltage * current)" causality="output" variability="continuous" initial="calculated" unit="W" displayUnit="uW" nominal="1e-4"/>
    <Float64 name="harvested_energy" valueReference="15" description="time integral of power since the start (with the Norton port: the source&apos;s work at the held terminal voltage, sum of h * voltage * source_current)" causality="output" variability="continuous" initial="calculated" unit="J" displayUnit="mJ" nominal="1e-4"/>
    <Float64 name="rms_voltage" valueReference="16" description="RMS voltage over the whole periods of the tip displacement in the trailing statistics.window" causality="output" variability="continuous" initial="calculated" unit="V"/>
    <Float64 name="mean_power" valueReference="17" description="mean power over the whole periods of the tip displacement in the trailing statistics.window" causality="output" variability="continuous" initial="calculated" unit="W" displayUnit="uW" nominal="1e-4"/>
    <Float64 name="frequency" valueReference="18" description="oscillation frequency of the tip: its whole periods in the trailing statistics.window (upward crossings of the window mean through a hysteresis band) over their duration (0 before two fit)" causality="output" variability="continuous" initial="calculated" unit="Hz" nominal="10"/>
    <Float64 name="lift" valueReference="19" description="resultant aerodynamic force on the beam (z)" causality="output" variability="continuous" initial="calculated" unit="N" displayUnit="mN" nominal="0.01"/>
    <Float64 name="piezo_strain_max" valueReference="20" description="largest absolute axial strain in the piezoelectric layer" causality="output" variability="continuous" initial="calculated" nominal="1e-4"/>
    <Float64 name="rms_tip_displacement" valueReference="21" description="RMS tip displacement over its whole periods in the trailing statistics.window" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm" nominal="0.01"/>
    <Float64 name="source_current" valueReference="22" description="Norton port: the patch&apos;s short-circuit source current i_s = -patch_capacitance * dV_p/dt, averaged over the last communication step (its integral over the steps is the source charge), positive out of the positive electrode into the circuit; any circuit" causality="output" variability="continuous" initial="calculated" unit="A" displayUnit="uA" nominal="1e-5"/>
    <Float64 name="storage_voltage" valueReference="23" description="circuit.kind = rectifier: storage capacitor voltage V_st (0 for the other circuits)" causality="output" variability="continuous" initial="calculated" unit="V"/>
    <Float64 name="stored_energy" valueReference="24" description="circuit.kind = rectifier: energy in the storage capacitor, storage.capacitance * V_st^2 / 2" causality="output" variability="continuous" initial="calculated" unit="J" displayUnit="uJ" nominal="1e-5"/>
    <Float64 name="rectified_energy" valueReference="25" description="circuit.kind = rectifier: energy the bridge delivered to the storage node (storage + load) since the start, integral of V_st * i_dc (per internal step: the step-mean V_st times the charge the storage equation says the bridge delivered; the circuit FMU&apos;s harvested_energy)" causality="output" variability="continuous" initial="calculated" unit="J" displayUnit="uJ" nominal="1e-5"/>
    <Float64 name="probe_displacement" valueReference="26" description="transverse (z) displacement of the beam&apos;s neutral axis at probe.position, from the element&apos;s shape functions (paper Eq. 2); at the default probe.position it is tip_displacement" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm" nominal="0.01"/>
    <String name="preset" valueReference="100" description="base configuration (paper, free_vibration, coarse, fast, medium); a parameter set to a value other than its start value overrides it, in any order; one set to exactly its start value leaves the preset&apos;s" causality="parameter" variability="fixed" initial="exact">
      <Start value="hinged_flag"/>
    </String>
    <Float64 name="statistics.window" valueReference="101" description="trailing window of frequency, rms_tip_displacement, rms_voltage and mean_power (over the whole periods of the tip displacement in it; the whole window before two fit)" causality="parameter" variability="fixed" initial="exact" unit="s" min="1e-6" max="1000000" start="0.5"/>
    <Float64 name="probe.position" valueReference="102" description="station of probe_displacement, measured from the root along the undeformed beam, in [0, beam.length]; the start value is the tip (beam.length; left at it, the probe follows the tip of any beam.length)" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" max="10" start="0.13"/>
    <Float64 name="beam.length" valueReference="200" description="beam length L along the flow (chord), Table 2" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0.001" max="10" start="0.13"/>
    <Float64 name="beam.width" valueReference="201" description="beam width b across the flow (span), Table 2" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="1e-4" max="10" start="0.06"/>
    <Float64 name="beam.thickness" valueReference="202" description="beam thickness h, Table 2" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="um" min="1e-6" max="0.1" start="2.5e-4" nominal="1e-4"/>
    <Float64 name="beam.density" valueReference="203" description="beam density, Table 2 (PET)" causality="parameter" variability="fixed" initial="exact" unit="kg/m3" min="1" max="100000" start="1400" nominal="1000"/>
    <Float64 name="beam.youngs_modulus" valueReference="204" description="beam Young&apos;s modulus E, Table 2 (PET)" causality="parameter" variability="fixed" initial="exact" unit="Pa" displayUnit="GPa" min="1000" max="1e13" start="5.4e9" nominal="1e9"/>
    <Int32 name="beam.elements" valueReference="205" description="number of ANCF elements, Table 2/3" causality="parameter" variability="fixed" initial="exact" min="1" max="500" start="12"/>
    <Enumeration name="beam.root" valueReference="206" description="boundary condition at x = 0 (the paper: clamped)" causality="parameter" variability="fixed" initial="exact" declaredType="EndCondition" start="1"/>
    <Enumeration name="beam.tip" valueReference="207" description="boundary condition at x = L (the paper: free)" causality="parameter" variability="fixed" initial="exact" declaredType="EndCondition" start="3"/>
    <Enumeration name="beam.curvature" valueReference="208" description="bending curvature measure (the paper&apos;s n^T r_xx, or the exact one)" causality="parameter" variability="fixed" initial="exact" declaredType="Curvature" start="1"/>
    <Int32 name="beam.axial_gauss_points" valueReference="209" description="Gauss points of the axial energy (2: no membrane locking)" causality="parameter" variability="fixed" initial="exact" min="1" max="6" start="2"/>
    <Float64 name="beam.axial_stabilisation" valueReference="210" description="weight c of the midpoint term that removes the 2-point rule&apos;s zero-energy axial mode" causality="parameter" variability="fixed" initial="exact" min="0" max="1000" start="1"/>
    <Int32 name="beam.bending_gauss_points" valueReference="211" description="Gauss points of the bending energy" causality="parameter" variability="fixed" initial="exact" min="1" max="6" start="3"/>
    <Boolean name="beam.hinge.enabled" valueReference="250" description="a revolute joint with a torsional spring-damper at beam.hinge.position (docs/multibody.md)" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="beam.hinge.position" valueReference="251" description="station of the joint along the undeformed beam, a node of the uniform mesh in [0, L); 0: the beam hinged to its clamp (beam.root clamped)" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" max="10" start="0.021666666666666667"/>
    <Float64 name="beam.hinge.stiffness" valueReference="252" description="torsional spring k_theta on the relative angle of the slopes either side of the joint" causality="parameter" variability="fixed" initial="exact" unit="N.m/rad" min="0" max="1000000" start="0.001" nominal="0.001"/>
    <Float64 name="beam.hinge.damping" valueReference="253" description="torsional damper c_theta on the relative angular rate of the joint" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" min="0" max="1000" start="0" nominal="1e-6"/>
    <Float64 name="beam.hinge.leading_stiffness_factor" valueReference="254" description="factor on EA and EI (not the mass) of the leading segment [0, beam.hinge.position]; large: a rigid leading segment" causality="parameter" variability="fixed" initial="exact" min="0.001" max="1e9" start="100"/>
    <Float64 name="patch.length" valueReference="300" description="patch length l_p along the beam (0: bare beam), Table 2" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" max="10" start="0.05"/>
    <Float64 name="patch.offset" valueReference="301" description="distance of the patch start from the root" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" max="10" start="0.08"/>
    <Float64 name="patch.width" valueReference="302" description="patch width w_p, Table 2" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="1e-6" max="10" start="0.016"/>
    <Float64 name="patch.pvdf_thickness" valueReference="303" description="PVDF thickness h_p, Table 2" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="um" min="1e-7" max="0.1" start="1.1e-4" nominal="1e-4"/>
    <Float64 name="patch.pvdf_density" valueReference="304" description="PVDF density, Table 2" causality="parameter" variability="fixed" initial="exact" unit="kg/m3" min="1" max="100000" start="1780" nominal="1000"/>
    <Float64 name="patch.pvdf_youngs_modulus" valueReference="305" description="PVDF constant-charge modulus c^D, Table 2" causality="parameter" variability="fixed" initial="exact" unit="Pa" displayUnit="GPa" min="1000" max="1e13" start="3e9" nominal="1e9"/>
    <Float64 name="patch.carrier_thickness" valueReference="306" description="PET carrier film thickness of the patch, Table 2" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="um" min="0" max="0.1" start="1.5e-4" nominal="1e-4"/>
    <Float64 name="piezo.constant" valueReference="400" description="piezoelectric constant b_p (Eq. 6; 8e8, see config.rs on the printed 8e11)" causality="parameter" variability="fixed" initial="exact" unit="V/m" min="0" max="1e13" start="8e8" nominal="1e9"/>
    <Float64 name="piezo.permittivity" valueReference="401" description="constant-strain permittivity eps^S, Table 2" causality="parameter" variability="fixed" initial="exact" unit="F/m" displayUnit="pF/m" min="1e-14" max="1e-6" start="1.14e-10" nominal="1e-10"/>
    <Float64 name="circuit.internal_resistance" valueReference="500" description="internal (leakage) resistance r of the patch, Table 2 (in parallel with the load; with the Norton port the circuit side holds it)" causality="parameter" variability="fixed" initial="exact" unit="Ohm" displayUnit="MOhm" min="0.001" max="1e15" start="4e8" nominal="1e8"/>
    <Boolean name="circuit.external" valueReference="501" description="Norton port: the patch is a current source (output source_current) whose circuit side, outside the FMU, holds patch_capacitance and circuit.internal_resistance in parallel with its load and returns the input terminal_voltage; replaces the load R" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="patch_capacitance" valueReference="502" description="constant-strain patch capacitance C^S = piezo.permittivity * patch.width * patch.length / patch.pvdf_thickness (Eq. 12): the Norton port&apos;s circuit side holds it" causality="calculatedParameter" variability="fixed" initial="calculated" unit="F" displayUnit="nF" nominal="1e-9"/>
    <Enumeration name="circuit.kind" valueReference="503" description="internal circuit when circuit.external is false: resistive (the load R, Eq. 13) or rectifier (bridge + storage + load, solved monolithically; the circuit FMU&apos;s circuit)" causality="parameter" variability="fixed" initial="exact" declaredType="CircuitKind" start="1"/>
    <Float64 name="storage.capacitance" valueReference="510" description="circuit.kind = rectifier: storage capacitance C_st" causality="parameter" variability="fixed" initial="exact" unit="F" displayUnit="uF" min="1e-15" max="1000" start="1e-5" nominal="1e-5"/>
    <Float64 name="storage.initial_voltage" valueReference="511" description="circuit.kind = rectifier: storage voltage V_st at the start" causality="parameter" variability="fixed" initial="exact" unit="V" min="0" max="1000" start="0"/>
    <Float64 name="diode.saturation_current" valueReference="520" description="circuit.kind = rectifier: Shockley saturation current I_S of each bridge diode (SPICE IS; start: Nexperia RB520S30 model)" causality="parameter" variability="fixed" initial="exact" unit="A" min="1e-20" max="1" start="7.409e-8" nominal="1e-7"/>
    <Float64 name="diode.emission_coefficient" valueReference="521" description="circuit.kind = rectifier: emission coefficient n (SPICE N; start: Nexperia RB520S30 model)" causality="parameter" variability="fixed" initial="exact" min="0.5" max="10" start="1.01"/>
    <Float64 name="diode.parallel_resistance" valueReference="522" description="circuit.kind = rectifier: resistance across each junction (the RB520S30 model&apos;s R1; 1e300: none)" causality="parameter" variability="fixed" initial="exact" unit="Ohm" displayUnit="MOhm" min="1" max="1e300" start="1.26e8" nominal="1e8"/>
    <Float64 name="diode.temperature" valueReference="523" description="circuit.kind = rectifier: junction temperature T [K], thermal voltage V_T = k T / q (start: SPICE&apos;s TNOM, 27 degC)" causality="parameter" variability="fixed" initial="exact" unit="K" min="1" max="1000" start="300.15"/>
    <Enumeration name="load.kind" valueReference="530" description="circuit.kind = rectifier: resistive, or threshold-switched (hysteretic, like a power manager&apos;s undervoltage lockout; switched at the end of each internal step)" causality="parameter" variability="fixed" initial="exact" declaredType="LoadKind" start="1"/>
    <Float64 name="load.resistance" valueReference="531" description="circuit.kind = rectifier: R_L of the resistive load on the storage (1e300: none; not the input load_resistance across the patch)" causality="parameter" variability="fixed" initial="exact" unit="Ohm" displayUnit="MOhm" min="0.001" max="1e300" start="1e7" nominal="1000000"/>
    <Float64 name="load.on_resistance" valueReference="532" description="circuit.kind = rectifier: R_on of the threshold load while connected" causality="parameter" variability="fixed" initial="exact" unit="Ohm" displayUnit="kOhm" min="0.001" max="1e300" start="100000" nominal="100000"/>
    <Float64 name="load.v_on" valueReference="533" description="circuit.kind = rectifier: the threshold load connects when V_st rises above it" causality="parameter" variability="fixed" initial="exact" unit="V" min="0" max="1000" start="3.3"/>
    <Float64 name="load.v_off" valueReference="534" description="circuit.kind = rectifier: the threshold load disconnects when V_st falls below it (&lt; load.v_on)" causality="parameter" variability="fixed" initial="exact" unit="V" min="0" max="1000" start="2.5"/>
    <Enumeration name="damping.model" valueReference="600" description="rayleigh: alpha, beta given; modal_ratio: from zeta (Eq. 14)" causality="parameter" variability="fixed" initial="exact" declaredType="DampingModel" start="1"/>
    <Float64 name="damping.alpha" valueReference="601" description="Rayleigh mass-proportional coefficient alpha, Table 2/3 (damping.model = rayleigh)" causality="parameter" variability="fixed" initial="exact" unit="1/s" min="0" max="10000" start="4.5"/>
    <Float64 name="damping.beta" valueReference="602" description="Rayleigh stiffness-proportional coefficient beta, Table 2/3 (damping.model = rayleigh)" causality="parameter" variability="fixed" initial="exact" unit="s" displayUnit="ms" min="0" max="1" start="1.3e-4" nominal="1e-4"/>
    <Float64 name="damping.zeta" valueReference="603" description="damping ratio of modes 1 and 2, Eq. 14 (damping.model = modal_ratio)" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0.01" nominal="0.01"/>
    <Float64 name="fluid.density" valueReference="700" description="air density rho_f (0: vacuum), Table 3" causality="parameter" variability="fixed" initial="exact" unit="kg/m3" min="0" max="10000" start="1.2"/>
    <Float64 name="fluid.kinematic_viscosity" valueReference="701" description="kinematic viscosity nu of the air (air at 20 C: 1.5e-5); sets the wake cores&apos; growth with age and the skin friction&apos;s Reynolds number" causality="parameter" variability="fixed" initial="exact" unit="m2/s" min="0" max="1" start="1.5e-5" nominal="1e-5"/>
    <Int32 name="aero.panels_chordwise" valueReference="800" description="bound panels along the chord, Table 3" causality="parameter" variability="fixed" initial="exact" min="1" max="2000" start="12"/>
    <Int32 name="aero.panels_spanwise" valueReference="801" description="bound panels across the span, Table 3" causality="parameter" variability="fixed" initial="exact" min="1" max="1000" start="4"/>
    <Enumeration name="aero.spanwise_spacing" valueReference="802" description="spanwise distribution of the panel edges (the paper: uniform)" causality="parameter" variability="fixed" initial="exact" declaredType="SpanwiseSpacing" start="1"/>
    <Float64 name="aero.wake_length" valueReference="803" description="total wake length behind the trailing edge, Table 3 (1.5 chords)" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" max="100" start="0.195"/>
    <Float64 name="aero.core_radius" valueReference="804" description="vortex core radius of the lattice&apos;s own segments, as a fraction of the chordwise panel length" causality="parameter" variability="fixed" initial="exact" min="1e-6" max="1" start="0.05"/>
    <Float64 name="aero.wake_core_radius" valueReference="808" description="vortex core radius of the committed wake, as a fraction of the chord" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0.02"/>
    <Float64 name="aero.wake_core_growth" valueReference="811" description="Squire&apos;s eddy-viscosity factor delta of the wake cores&apos; viscous growth r_c^2 = r_c0^2 + 4 alpha delta nu age (0: constant cores)" causality="parameter" variability="fixed" initial="exact" min="0" max="1000000" start="10"/>
    <Float64 name="aero.lattice_convection_core" valueReference="812" description="least vortex core of the bound lattice&apos;s segments in the free wake&apos;s convection, as a fraction of the chordwise panel length (docs/robustness.md)" causality="parameter" variability="fixed" initial="exact" min="0" max="10" start="0.5"/>
    <Boolean name="aero.free_wake" valueReference="805" description="convect the wake with the local velocity (false: with the free stream)" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Boolean name="aero.symmetric" valueReference="806" description="use the mid-span symmetry plane (exact without torsion)" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Boolean name="aero.lattice_per_step" valueReference="809" description="build the lattice&apos;s influence matrix once per time step instead of at every coupling sub-iteration (the fast preset&apos;s)" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Boolean name="aero.added_mass_at_ring_centre" valueReference="810" description="apply the non-circulatory pressure at the ring centres (keeps the bending modes above the flutter band stable without structural damping; lowers the limit cycle on a given lattice: docs/robustness.md)" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Enumeration name="aero.skin_friction" valueReference="813" description="viscous skin-friction drag along the deformed plate, which tensions it (off: the paper&apos;s inviscid model; docs/paper.md)" causality="parameter" variability="fixed" initial="exact" declaredType="SkinFriction" start="1"/>
    <Float64 name="aero.transition_reynolds" valueReference="814" description="local Reynolds number of the boundary layer&apos;s transition with aero.skin_friction = transition" causality="parameter" variability="fixed" initial="exact" min="1" max="1e9" start="500000" nominal="100000"/>
    <Int32 name="aero.max_wake_rows" valueReference="807" description="cap on the committed wake rows (bounds memory, also at zero flow speed)" causality="parameter" variability="fixed" initial="exact" min="1" max="100000" start="200"/>
    <Float64 name="solver.time_step" valueReference="900" description="internal time step, Table 3; each doStep takes ceil(h / time_step) equal sub-steps" causality="parameter" variability="fixed" initial="exact" unit="s" displayUnit="ms" min="1e-6" max="1" start="2e-4" nominal="1e-4"/>
    <Float64 name="solver.rho_inf" valueReference="901" description="spectral radius at infinity of the generalised-alpha scheme" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0.9"/>
    <Float64 name="solver.newton_tolerance" valueReference="902" description="relative residual tolerance of the Newton iteration" causality="parameter" variability="fixed" initial="exact" min="1e-16" max="1" start="1e-8" nominal="1e-8"/>
    <Int32 name="solver.newton_max_iterations" valueReference="903" description="maximum Newton iterations per step" causality="parameter" variability="fixed" initial="exact" min="1" max="1000" start="20"/>
    <Float64 name="solver.coupling_tolerance" valueReference="904" description="relative tolerance of the aero-structure sub-iterations" causality="parameter" variability="fixed" initial="exact" min="1e-16" max="1" start="1e-6" nominal="1e-6"/>
    <Int32 name="solver.coupling_max_iterations" valueReference="905" description="maximum aero-structure sub-iterations per step" causality="parameter" variability="fixed" initial="exact" min="1" max="1000" start="30"/>
    <Float64 name="solver.trailing_edge_travel" valueReference="906" description="largest trailing-edge travel per internal step as a fraction of the chordwise panel length; a step that would move the trailing edge further is done as 2^k equal sub-steps (k &lt;= 4); 0: off" causality="parameter" variability="fixed" initial="exact" min="0" max="10" start="0.5"/>
    <Enumeration name="solver.model" valueReference="907" description="full: the coupled model; reduced: the reduced-order model of the paper preset (flutter_physics::rom, data/rom_paper.json), solver.time_step its step, other values than the paper&apos;s outside circuit.* and solver.* refused at initialization" causality="parameter" variability="fixed" initial="exact" declaredType="PhysicsModel" start="1"/>
    <Int32 name="solver.threads" valueReference="950" description="worker threads of this instance (0: automatic: $RAYON_NUM_THREADS if set, else one per core, at most 8); the importer&apos;s thread waits while they work; results are bit-identical for any count" causality="parameter" variability="fixed" initial="exact" min="0" max="64" start="0"/>
    <Float64 name="excitation.force" valueReference="1000" description="total distributed force (+z) that starts the flutter, paper §3.2" causality="parameter" variability="fixed" initial="exact" unit="N" displayUnit="mN" min="-100" max="100" start="0.093" nominal="0.1"/>
    <Float64 name="excitation.duration" valueReference="1001" description="duration of the starting force from t = 0, paper §3.2" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" max="1000000" start="0.1"/>
    <Float64 name="initial.tip_deflection" valueReference="1100" description="initial static deflection, released at rest, of the point at initial.deflection_position (the tip unless set), paper §3.1" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="-10" max="10" start="0" nominal="0.01"/>
    <Float64 name="initial.deflection_position" valueReference="1101" description="where the initial deflection is applied (a vertical point load there, removed at t = 0), from the root along the undeformed beam, in (0, beam.length]; the paper&apos;s Fig. 8 applies it at the centre; the start value of the presets other than free_vibration is the tip (beam.length; left at it, it follows the tip of any beam.length)" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" max="10" start="0.13"/>
    <Float64 name="beam_shape" valueReference="27" description="transverse (z) displacement of the beam&apos;s neutral axis at the 21 stations s_i = beam.length * i/20, i = 0..20 (root to tip), from the element&apos;s shape functions (paper Eq. 2), as probe_displacement; the last is tip_displacement (FMI 3.0 only)" causality="output" variability="continuous" initial="calculated" unit="m">
      <Dimension start="21"/>
    </Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="10" dependencies=""/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="12" dependencies="2"/>
    <Output valueReference="13" dependencies="1"/>
    <Output valueReference="14" dependencies="1 2"/>
    <Output valueReference="15" dependencies=""/>
    <Output valueReference="16" dependencies=""/>
    <Output valueReference="17" dependencies=""/>
    <Output valueReference="18" dependencies=""/>
    <Output valueReference="19" dependencies=""/>
    <Output valueReference="20" dependencies=""/>
    <Output valueReference="21" dependencies=""/>
    <Output valueReference="22" dependencies=""/>
    <Output valueReference="23" dependencies=""/>
    <Output valueReference="24" dependencies=""/>
    <Output valueReference="25" dependencies=""/>
    <Output valueReference="26" dependencies=""/>
    <Output valueReference="27" dependencies=""/>
    <InitialUnknown valueReference="10" dependencies="0 1 100 101 102 200 201 202 203 204 205 206 207 208 209 210 211 250 251 252 253 254 300 301 302 303 304 305 306 400 401 500 501 503 510 511 520 521 522 523 530 531 532 533 534 600 601 602 603 700 701 800 801 802 803 804 808 811 812 805 806 809 810 813 814 807 900 901 902 903 904 905 906 907 950 1000 1001 1100 1101"/>
    <InitialUnknown valueReference="11" dependencies="0 1 100 101 102 200 201 202 203 204 205 206 207 208 209 210 211 250 251 252 253 254 300 301 302 303 304 305 306 400 401 500 501 503 510 511 520 521 522 523 530 531 532 533 534 600 601 602 603 700 701 800 801 802 803 804 808 811 812 805 806 809 810 813 814 807 900 901 902 903 904 905 906 907 950 1000 1001 1100 1101"/>
    <InitialUnknown valueReference="12" dependencies="0 1 2 100 101 102 200 201 202 203 204 205 206 207 208 209 210 211 250 251 252 253 254 300 301 302 303 304 305 306 400 401 500 501 503 510 511 520 521 522 523 530 531 532 533 534 600 601 602 603 700 701 800 801 802 803 804 808 811 812 805 806 809 810 813 814 807 900 901 902 903 904 905 906 907 950 1000 1001 1100 1101"/>
    <InitialUnknown valueReference="13" dependencies="0 1 100 101 102 200 201 202 203 204 205 206 207 208 209 210 211 250 251 252 253 254 300 301 302 303 304 305 306 400 401 500 501 503 510 511 520 521 522 523 530 531 532 533 534 600 601 602 603 700 701 800 801 802 803 804 808 811 812 805 806 809 810 813 814 807 900 901 902 903 904 905 906 907 950 1000 1001 1100 1101"/>
    <InitialUnknown valueReference="14" dependencies="0 1 2 100 101 102 200 201 202 203 204 205 206 207 208 209 210 211 250 251 252 253 254 300 301 302 303 304 305 306 400 401 500 501 503 510 511 520 521 522 523 530 531 532 533 534 600 601 602 603 700 701 800 801 802 803 804 808 811 812 805 806 809 810 813 814 807 900 901 902 903 904 905 906 907 950 1000 1001 1100 1101"/>
    <InitialUnknown valueReference="15" dependencies="0 1 100 101 102 200 201 202 203 204 205 206 207 208 209 210 211 250 251 252 253 254 300 301 302 303 304 305 306 400 401 500 501 503 510 511 520 521 522 523 530 531 532 533 534 600 601 602 603 700 701 800 801 802 803 804 808 811 812 805 806 809 810 813 814 807 900 901 902 903 904 905 906 907 950 1000 1001 1100 1101"/>
    <InitialUnknown valueReference="16" dependencies="0 1 100 101 102 200 201 202 203 204 205 206 207 208 209 210 211 250 251 252 253 254 300 301 302 303 304 305 306 400 401 500 501 503 510 511 520 521 522 523 530 531 532 533 534 600 601 602 603 700 701 800 801 802 803 804 808 811 812 805 806 809 810 813 814 807 900 901 902 903 904 905 906 907 950 1000 1001 1100 1101"/>
    <InitialUnknown valueReference="17" dependencies="0 1 100 101 102 200 201 202 203 204 205 206 207 208 209 210 211 250 251 252 253 254 300 301 302 303 304 305 306 400 401 500 501 503 510 511 520 521 522 523 530 531 532 533 534 600 601 602 603 700 701 800 801 802 803 804 808 811 812 805 806 809 810 813 814 807 900 901 902 903 904 905 906 907 950 1000 1001 1100 1101"/>
    <InitialUnknown valueReference="18" dependencies="0 1 100 101 102 200 201 202 203 204 205 206 207 208 209 210 211 250 251 252 253 254 300 301 302 303 304 305 306 400 401 500 501 503 510 511 520 521 522 523 530 531 532 533 534 600 601 602 603 700 701 800 801 802 803 804 808 811 812 805 806 809 810 813 814 807 900 901 902 903 904 905 906 907 950 1000 1001 1100 1101"/>
    <InitialUnknown valueReference="19" dependencies="0 1 100 101 102 200 201 202 203 204 205 206 207 208 209 210 211 250 251 252 253 254 300 301 302 303 304 305 306 400 401 500 501 503 510 511 520 521 522 523 530 531 532 533 534 600 601 602 603 700 701 800 801 802 803 804 808 811 812 805 806 809 810 813 814 807 900 901 902 903 904 905 906 907 950 1000 1001 1100 1101"/>
    <InitialUnknown valueReference="20" dependencies="0 1 100 101 102 200 201 202 203 204 205 206 207 208 209 210 211 250 251 252 253 254 300 301 302 303 304 305 306 400 401 500 501 503 510 511 520 521 522 523 530 531 532 533 534 600 601 602 603 700 701 800 801 802 803 804 808 811 812 805 806 809 810 813 814 807 900 901 902 903 904 905 906 907 950 1000 1001 1100 1101"/>
    <InitialUnknown valueReference="21" dependencies="0 1 100 101 102 200 201 202 203 204 205 206 207 208 209 210 211 250 251 252 253 254 300 301 302 303 304 305 306 400 401 500 501 503 510 511 520 521 522 523 530 531 532 533 534 600 601 602 603 700 701 800 801 802 803 804 808 811 812 805 806 809 810 813 814 807 900 901 902 903 904 905 906 907 950 1000 1001 1100 1101"/>
    <InitialUnknown valueReference="22" dependencies="0 1 100 101 102 200 201 202 203 204 205 206 207 208 209 210 211 250 251 252 253 254 300 301 302 303 304 305 306 400 401 500 501 503 510 511 520 521 522 523 530 531 532 533 534 600 601 602 603 700 701 800 801 802 803 804 808 811 812 805 806 809 810 813 814 807 900 901 902 903 904 905 906 907 950 1000 1001 1100 1101"/>
    <InitialUnknown valueReference="23" dependencies="0 1 100 101 102 200 201 202 203 204 205 206 207 208 209 210 211 250 251 252 253 254 300 301 302 303 304 305 306 400 401 500 501 503 510 511 520 521 522 523 530 531 532 533 534 600 601 602 603 700 701 800 801 802 803 804 808 811 812 805 806 809 810 813 814 807 900 901 902 903 904 905 906 907 950 1000 1001 1100 1101"/>
    <InitialUnknown valueReference="24" dependencies="0 1 100 101 102 200 201 202 203 204 205 206 207 208 209 210 211 250 251 252 253 254 300 301 302 303 304 305 306 400 401 500 501 503 510 511 520 521 522 523 530 531 532 533 534 600 601 602 603 700 701 800 801 802 803 804 808 811 812 805 806 809 810 813 814 807 900 901 902 903 904 905 906 907 950 1000 1001 1100 1101"/>
    <InitialUnknown valueReference="25" dependencies="0 1 100 101 102 200 201 202 203 204 205 206 207 208 209 210 211 250 251 252 253 254 300 301 302 303 304 305 306 400 401 500 501 503 510 511 520 521 522 523 530 531 532 533 534 600 601 602 603 700 701 800 801 802 803 804 808 811 812 805 806 809 810 813 814 807 900 901 902 903 904 905 906 907 950 1000 1001 1100 1101"/>
    <InitialUnknown valueReference="26" dependencies="0 1 100 101 102 200 201 202 203 204 205 206 207 208 209 210 211 250 251 252 253 254 300 301 302 303 304 305 306 400 401 500 501 503 510 511 520 521 522 523 530 531 532 533 534 600 601 602 603 700 701 800 801 802 803 804 808 811 812 805 806 809 810 813 814 807 900 901 902 903 904 905 906 907 950 1000 1001 1100 1101"/>
    <InitialUnknown valueReference="502" dependencies="100 101 102 200 201 202 203 204 205 206 207 208 209 210 211 250 251 252 253 254 300 301 302 303 304 305 306 400 401 500 501 503 510 511 520 521 522 523 530 531 532 533 534 600 601 602 603 700 701 800 801 802 803 804 808 811 812 805 806 809 810 813 814 807 900 901 902 903 904 905 906 907 950 1000 1001 1100 1101"/>
    <InitialUnknown valueReference="27" dependencies="0 1 100 101 102 200 201 202 203 204 205 206 207 208 209 210 211 250 251 252 253 254 300 301 302 303 304 305 306 400 401 500 501 503 510 511 520 521 522 523 530 531 532 533 534 600 601 602 603 700 701 800 801 802 803 804 808 811 812 805 806 809 810 813 814 807 900 901 902 903 904 905 906 907 950 1000 1001 1100 1101"/>
  </ModelStructure>
</fmiModelDescription>
