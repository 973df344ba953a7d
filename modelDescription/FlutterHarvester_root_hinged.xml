<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="FlutterHarvester_root_hinged" guid="{150ebebd-5a3b-c42d-03d2-29c0538e23ca}" description="Piezoelectric flutter energy harvester: nonlinear ANCF beam + 3D UVLM + piezo circuit; start values: preset root_hinged" generationTool="flutter_harvester 0.1.0 (cargo xtask codegen)" version="0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="flutter_harvester_root_hinged" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <SimpleType name="EndCondition" description="boundary condition at one end of the beam">
      <Enumeration>
        <Item name="clamped" value="1" description="position and slope fixed"/>
        <Item name="pinned" value="2" description="position fixed, slope free"/>
        <Item name="free" value="3" description="nothing prescribed"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="SpanwiseSpacing" description="spanwise distribution of the vortex lattice&apos;s panel edges">
      <Enumeration>
        <Item name="uniform" value="1" description="equal panel widths (the paper&apos;s)"/>
        <Item name="cosine" value="2" description="cosine spacing, finer at the tips"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Curvature" description="bending curvature measure of the ANCF element">
      <Enumeration>
        <Item name="paper" value="1" description="kappa = n^T r_xx (the paper&apos;s, exact for |r_x| = 1)"/>
        <Item name="exact" value="2" description="kappa = (r_x x r_xx) / |r_x|^3"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="DampingModel" description="how the Rayleigh damping C = alpha M + beta K is given">
      <Enumeration>
        <Item name="rayleigh" value="1" description="alpha and beta given directly (damping.alpha, damping.beta)"/>
        <Item name="modal_ratio" value="2" description="alpha, beta from equal damping ratios of modes 1 and 2 (damping.zeta, Eq. 14)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="CircuitKind" description="the internal circuit across the patch (when circuit.external is false)">
      <Enumeration>
        <Item name="resistive" value="1" description="the load R (input load_resistance) in parallel with circuit.internal_resistance (Eq. 13)"/>
        <Item name="rectifier" value="2" description="a full-bridge rectifier (diode.*) charging storage.capacitance with load.* across it, solved monolithically with the beam"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="LoadKind" description="what loads the storage capacitor">
      <Enumeration>
        <Item name="resistive" value="1" description="load.resistance across the storage"/>
        <Item name="threshold" value="2" description="load.on_resistance, connected above load.v_on and disconnected below load.v_off (an undervoltage lockout)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="PhysicsModel" description="which model of the harvester runs behind the same interface">
      <Enumeration>
        <Item name="full" value="1" description="the coupled model: ANCF beam, vortex lattice, patch and circuit"/>
        <Item name="reduced" value="2" description="the reduced-order model identified from the paper preset (one flutter mode, the same patch and circuit); it represents the inputs, circuit.* and solver.* only"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="SkinFriction" description="viscous skin-friction drag on both faces of the plate, the local flat-plate law at each station">
      <Enumeration>
        <Item name="off" value="1" description="no viscous drag (the paper&apos;s inviscid model)"/>
        <Item name="laminar" value="2" description="Blasius, c_f = 0.664 Re_s^-1/2"/>
        <Item name="turbulent" value="3" description="power law, c_f = 0.0592 Re_s^-1/5"/>
        <Item name="transition" value="4" description="laminar below aero.transition_reynolds, turbulent above"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="events: initialization, steps landed, state save/restore, reset"/>
    <Category name="logStatusWarning" description="warnings"/>
    <Category name="logStatusDiscard" description="fmi2Discard: the physics cannot go on (message says why)"/>
    <Category name="logStatusError" description="fmi2Error: illegal calls and invalid values (always logged)"/>
    <Category name="logStatusFatal" description="fmi2Fatal: internal errors (always logged)"/>
    <Category name="logCalls" description="every fmi2 function call"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="0.5" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="flow_speed" valueReference="0" description="flow speed U along +x (start: fluid.flow_speed, Table 3 / Fig. 9)" causality="input" variability="continuous">
      <Real unit="m/s" min="0" max="100" start="15"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="load_resistance" valueReference="1" description="load resistance R across the patch (start: Table 2, 1 MOhm); unused with the Norton port (circuit.external)" causality="input" variability="continuous">
      <Real unit="Ohm" displayUnit="MOhm" min="0.001" max="1e15" start="1000000" nominal="1000000"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="terminal_voltage" valueReference="2" description="Norton port (circuit.external): terminal voltage V imposed by the external circuit, held over the communication step; drives the electric force on the beam" causality="input" variability="continuous">
      <Real unit="V" min="-10000" max="10000" start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="tip_displacement" valueReference="10" description="transverse (z) displacement of the beam tip" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm" nominal="0.01"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="tip_velocity" valueReference="11" description="transverse (z) velocity of the beam tip" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="voltage" valueReference="12" description="voltage across the patch electrodes (the held terminal_voltage with the Norton port)" causality="output" variability="continuous" initial="calculated">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="current" valueReference="13" description="current through the load R; with the Norton port (circuit.external) the source_current; with circuit.kind = rectifier the current into the bridge" causality="output" variability="continuous" initial="calculated">
      <Real unit="A" displayUnit="uA" nominal="1e-5"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="power" valueReference="14" description="electric power delivered to the load, by the Norton source to the circuit, or into the rectifier&apos;s bridge (voltage * current)" causality="output" variability="continuous" initial="calculated">
      <Real unit="W" displayUnit="uW" nominal="1e-4"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="harvested_energy" valueReference="15" description="time integral of power since the start (with the Norton port: the source&apos;s work at the held terminal voltage, sum of h * voltage * source_current)" causality="output" variability="continuous" initial="calculated">
      <Real unit="J" displayUnit="mJ" nominal="1e-4"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="rms_voltage" valueReference="16" description="RMS voltage over the whole periods of the tip displacement in the trailing statistics.window" causality="output" variability="continuous" initial="calculated">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="mean_power" valueReference="17" description="mean power over the whole periods of the tip displacement in the trailing statistics.window" causality="output" variability="continuous" initial="calculated">
      <Real unit="W" displayUnit="uW" nominal="1e-4"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="frequency" valueReference="18" description="oscillation frequency of the tip: its whole periods in the trailing statistics.window (upward crossings of the window mean through a hysteresis band) over their duration (0 before two fit)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Hz" nominal="10"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="lift" valueReference="19" description="resultant aerodynamic force on the beam (z)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N" displayUnit="mN" nominal="0.01"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="piezo_strain_max" valueReference="20" description="largest absolute axial strain in the piezoelectric layer" causality="output" variability="continuous" initial="calculated">
      <Real nominal="1e-4"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="rms_tip_displacement" valueReference="21" description="RMS tip displacement over its whole periods in the trailing statistics.window" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm" nominal="0.01"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="source_current" valueReference="22" description="Norton port: the patch&apos;s short-circuit source current i_s = -patch_capacitance * dV_p/dt, averaged over the last communication step (its integral over the steps is the source charge), positive out of the positive electrode into the circuit; any circuit" causality="output" variability="continuous" initial="calculated">
      <Real unit="A" displayUnit="uA" nominal="1e-5"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="storage_voltage" valueReference="23" description="circuit.kind = rectifier: storage capacitor voltage V_st (0 for the other circuits)" causality="output" variability="continuous" initial="calculated">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="stored_energy" valueReference="24" description="circuit.kind = rectifier: energy in the storage capacitor, storage.capacitance * V_st^2 / 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="J" displayUnit="uJ" nominal="1e-5"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="rectified_energy" valueReference="25" description="circuit.kind = rectifier: energy the bridge delivered to the storage node (storage + load) since the start, integral of V_st * i_dc (per internal step: the step-mean V_st times the charge the storage equation says the bridge delivered; the circuit FMU&apos;s harvested_energy)" causality="output" variability="continuous" initial="calculated">
      <Real unit="J" displayUnit="uJ" nominal="1e-5"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="probe_displacement" valueReference="26" description="transverse (z) displacement of the beam&apos;s neutral axis at probe.position, from the element&apos;s shape functions (paper Eq. 2); at the default probe.position it is tip_displacement" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm" nominal="0.01"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="preset" valueReference="100" description="base configuration (paper, free_vibration, coarse, fast, medium); a parameter set to a value other than its start value overrides it, in any order; one set to exactly its start value leaves the preset&apos;s" causality="parameter" variability="fixed" initial="exact">
      <String start="root_hinged"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="statistics.window" valueReference="101" description="trailing window of frequency, rms_tip_displacement, rms_voltage and mean_power (over the whole periods of the tip displacement in it; the whole window before two fit)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-6" max="1000000" start="0.5"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="probe.position" valueReference="102" description="station of probe_displacement, measured from the root along the undeformed beam, in [0, beam.length]; the start value is the tip (beam.length; left at it, the probe follows the tip of any beam.length)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" max="10" start="0.13"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="beam.length" valueReference="200" description="beam length L along the flow (chord), Table 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0.001" max="10" start="0.13"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="beam.width" valueReference="201" description="beam width b across the flow (span), Table 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="1e-4" max="10" start="0.06"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="beam.thickness" valueReference="202" description="beam thickness h, Table 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" min="1e-6" max="0.1" start="2.5e-4" nominal="1e-4"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="beam.density" valueReference="203" description="beam density, Table 2 (PET)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" min="1" max="100000" start="1400" nominal="1000"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="beam.youngs_modulus" valueReference="204" description="beam Young&apos;s modulus E, Table 2 (PET)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="GPa" min="1000" max="1e13" start="5.4e9" nominal="1e9"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="beam.elements" valueReference="205" description="number of ANCF elements, Table 2/3" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="500" start="12"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="beam.root" valueReference="206" description="boundary condition at x = 0 (the paper: clamped)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="EndCondition" start="1"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="beam.tip" valueReference="207" description="boundary condition at x = L (the paper: free)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="EndCondition" start="3"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="beam.curvature" valueReference="208" description="bending curvature measure (the paper&apos;s n^T r_xx, or the exact one)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Curvature" start="1"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="beam.axial_gauss_points" valueReference="209" description="Gauss points of the axial energy (2: no membrane locking)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="6" start="2"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="beam.axial_stabilisation" valueReference="210" description="weight c of the midpoint term that removes the 2-point rule&apos;s zero-energy axial mode" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000" start="1"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="beam.bending_gauss_points" valueReference="211" description="Gauss points of the bending energy" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="6" start="3"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="beam.hinge.enabled" valueReference="250" description="a revolute joint with a torsional spring-damper at beam.hinge.position (docs/multibody.md)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="beam.hinge.position" valueReference="251" description="station of the joint along the undeformed beam, a node of the uniform mesh in [0, L); 0: the beam hinged to its clamp (beam.root clamped)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" max="10" start="0"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="beam.hinge.stiffness" valueReference="252" description="torsional spring k_theta on the relative angle of the slopes either side of the joint" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0" max="1000000" start="0.01" nominal="0.001"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="beam.hinge.damping" valueReference="253" description="torsional damper c_theta on the relative angular rate of the joint" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0" max="1000" start="0" nominal="1e-6"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="beam.hinge.leading_stiffness_factor" valueReference="254" description="factor on EA and EI (not the mass) of the leading segment [0, beam.hinge.position]; large: a rigid leading segment" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.001" max="1e9" start="1"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="patch.length" valueReference="300" description="patch length l_p along the beam (0: bare beam), Table 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" max="10" start="0.05"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="patch.offset" valueReference="301" description="distance of the patch start from the root" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" max="10" start="0.05416666666666667"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="patch.width" valueReference="302" description="patch width w_p, Table 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="1e-6" max="10" start="0.016"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="patch.pvdf_thickness" valueReference="303" description="PVDF thickness h_p, Table 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" min="1e-7" max="0.1" start="1.1e-4" nominal="1e-4"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="patch.pvdf_density" valueReference="304" description="PVDF density, Table 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" min="1" max="100000" start="1780" nominal="1000"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="patch.pvdf_youngs_modulus" valueReference="305" description="PVDF constant-charge modulus c^D, Table 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="GPa" min="1000" max="1e13" start="3e9" nominal="1e9"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="patch.carrier_thickness" valueReference="306" description="PET carrier film thickness of the patch, Table 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" min="0" max="0.1" start="1.5e-4" nominal="1e-4"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="piezo.constant" valueReference="400" description="piezoelectric constant b_p (Eq. 6; 8e8, see config.rs on the printed 8e11)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/m" min="0" max="1e13" start="8e8" nominal="1e9"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="piezo.permittivity" valueReference="401" description="constant-strain permittivity eps^S, Table 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="F/m" displayUnit="pF/m" min="1e-14" max="1e-6" start="1.14e-10" nominal="1e-10"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="circuit.internal_resistance" valueReference="500" description="internal (leakage) resistance r of the patch, Table 2 (in parallel with the load; with the Norton port the circuit side holds it)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Ohm" displayUnit="MOhm" min="0.001" max="1e15" start="4e8" nominal="1e8"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="circuit.external" valueReference="501" description="Norton port: the patch is a current source (output source_current) whose circuit side, outside the FMU, holds patch_capacitance and circuit.internal_resistance in parallel with its load and returns the input terminal_voltage; replaces the load R" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="patch_capacitance" valueReference="502" description="constant-strain patch capacitance C^S = piezo.permittivity * patch.width * patch.length / patch.pvdf_thickness (Eq. 12): the Norton port&apos;s circuit side holds it" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="F" displayUnit="nF" nominal="1e-9"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="circuit.kind" valueReference="503" description="internal circuit when circuit.external is false: resistive (the load R, Eq. 13) or rectifier (bridge + storage + load, solved monolithically; the circuit FMU&apos;s circuit)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="CircuitKind" start="1"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="storage.capacitance" valueReference="510" description="circuit.kind = rectifier: storage capacitance C_st" causality="parameter" variability="fixed" initial="exact">
      <Real unit="F" displayUnit="uF" min="1e-15" max="1000" start="1e-5" nominal="1e-5"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="storage.initial_voltage" valueReference="511" description="circuit.kind = rectifier: storage voltage V_st at the start" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="0" max="1000" start="0"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="diode.saturation_current" valueReference="520" description="circuit.kind = rectifier: Shockley saturation current I_S of each bridge diode (SPICE IS; start: Nexperia RB520S30 model)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="A" min="1e-20" max="1" start="7.409e-8" nominal="1e-7"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="diode.emission_coefficient" valueReference="521" description="circuit.kind = rectifier: emission coefficient n (SPICE N; start: Nexperia RB520S30 model)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.5" max="10" start="1.01"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="diode.parallel_resistance" valueReference="522" description="circuit.kind = rectifier: resistance across each junction (the RB520S30 model&apos;s R1; 1e300: none)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Ohm" displayUnit="MOhm" min="1" max="1e300" start="1.26e8" nominal="1e8"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="diode.temperature" valueReference="523" description="circuit.kind = rectifier: junction temperature T [K], thermal voltage V_T = k T / q (start: SPICE&apos;s TNOM, 27 degC)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="K" min="1" max="1000" start="300.15"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="load.kind" valueReference="530" description="circuit.kind = rectifier: resistive, or threshold-switched (hysteretic, like a power manager&apos;s undervoltage lockout; switched at the end of each internal step)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="LoadKind" start="1"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="load.resistance" valueReference="531" description="circuit.kind = rectifier: R_L of the resistive load on the storage (1e300: none; not the input load_resistance across the patch)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Ohm" displayUnit="MOhm" min="0.001" max="1e300" start="1e7" nominal="1000000"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="load.on_resistance" valueReference="532" description="circuit.kind = rectifier: R_on of the threshold load while connected" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Ohm" displayUnit="kOhm" min="0.001" max="1e300" start="100000" nominal="100000"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="load.v_on" valueReference="533" description="circuit.kind = rectifier: the threshold load connects when V_st rises above it" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="0" max="1000" start="3.3"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="load.v_off" valueReference="534" description="circuit.kind = rectifier: the threshold load disconnects when V_st falls below it (&lt; load.v_on)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="0" max="1000" start="2.5"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="damping.model" valueReference="600" description="rayleigh: alpha, beta given; modal_ratio: from zeta (Eq. 14)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="DampingModel" start="1"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="damping.alpha" valueReference="601" description="Rayleigh mass-proportional coefficient alpha, Table 2/3 (damping.model = rayleigh)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0" max="10000" start="4.5"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="damping.beta" valueReference="602" description="Rayleigh stiffness-proportional coefficient beta, Table 2/3 (damping.model = rayleigh)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" displayUnit="ms" min="0" max="1" start="1.3e-4" nominal="1e-4"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="damping.zeta" valueReference="603" description="damping ratio of modes 1 and 2, Eq. 14 (damping.model = modal_ratio)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0.01" nominal="0.01"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="fluid.density" valueReference="700" description="air density rho_f (0: vacuum), Table 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" min="0" max="10000" start="1.2"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="fluid.kinematic_viscosity" valueReference="701" description="kinematic viscosity nu of the air (air at 20 C: 1.5e-5); sets the wake cores&apos; growth with age and the skin friction&apos;s Reynolds number" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2/s" min="0" max="1" start="1.5e-5" nominal="1e-5"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="aero.panels_chordwise" valueReference="800" description="bound panels along the chord, Table 3" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2000" start="12"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="aero.panels_spanwise" valueReference="801" description="bound panels across the span, Table 3" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="1000" start="4"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="aero.spanwise_spacing" valueReference="802" description="spanwise distribution of the panel edges (the paper: uniform)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="SpanwiseSpacing" start="1"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="aero.wake_length" valueReference="803" description="total wake length behind the trailing edge, Table 3 (1.5 chords)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" max="100" start="0.195"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="aero.core_radius" valueReference="804" description="vortex core radius of the lattice&apos;s own segments, as a fraction of the chordwise panel length" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-6" max="1" start="0.05"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="aero.wake_core_radius" valueReference="808" description="vortex core radius of the committed wake, as a fraction of the chord" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0.02"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="aero.wake_core_growth" valueReference="811" description="Squire&apos;s eddy-viscosity factor delta of the wake cores&apos; viscous growth r_c^2 = r_c0^2 + 4 alpha delta nu age (0: constant cores)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" start="10"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="aero.lattice_convection_core" valueReference="812" description="least vortex core of the bound lattice&apos;s segments in the free wake&apos;s convection, as a fraction of the chordwise panel length (docs/robustness.md)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="10" start="0.5"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="aero.free_wake" valueReference="805" description="convect the wake with the local velocity (false: with the free stream)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="aero.symmetric" valueReference="806" description="use the mid-span symmetry plane (exact without torsion)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="aero.lattice_per_step" valueReference="809" description="build the lattice&apos;s influence matrix once per time step instead of at every coupling sub-iteration (the fast preset&apos;s)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="aero.added_mass_at_ring_centre" valueReference="810" description="apply the non-circulatory pressure at the ring centres (keeps the bending modes above the flutter band stable without structural damping; lowers the limit cycle on a given lattice: docs/robustness.md)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="aero.skin_friction" valueReference="813" description="viscous skin-friction drag along the deformed plate, which tensions it (off: the paper&apos;s inviscid model; docs/paper.md)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="SkinFriction" start="1"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="aero.transition_reynolds" valueReference="814" description="local Reynolds number of the boundary layer&apos;s transition with aero.skin_friction = transition" causality="parameter" variability="fixed" initial="exact">
      <Real min="1" max="1e9" start="500000" nominal="100000"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="aero.max_wake_rows" valueReference="807" description="cap on the committed wake rows (bounds memory, also at zero flow speed)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="100000" start="200"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="solver.time_step" valueReference="900" description="internal time step, Table 3; each doStep takes ceil(h / time_step) equal sub-steps" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" displayUnit="ms" min="1e-6" max="1" start="2e-4" nominal="1e-4"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="solver.rho_inf" valueReference="901" description="spectral radius at infinity of the generalised-alpha scheme" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0.9"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="solver.newton_tolerance" valueReference="902" description="relative residual tolerance of the Newton iteration" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-16" max="1" start="1e-8" nominal="1e-8"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="solver.newton_max_iterations" valueReference="903" description="maximum Newton iterations per step" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="1000" start="20"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="solver.coupling_tolerance" valueReference="904" description="relative tolerance of the aero-structure sub-iterations" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-16" max="1" start="1e-6" nominal="1e-6"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="solver.coupling_max_iterations" valueReference="905" description="maximum aero-structure sub-iterations per step" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="1000" start="30"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="solver.trailing_edge_travel" valueReference="906" description="largest trailing-edge travel per internal step as a fraction of the chordwise panel length; a step that would move the trailing edge further is done as 2^k equal sub-steps (k &lt;= 4); 0: off" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="10" start="0.5"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="solver.model" valueReference="907" description="full: the coupled model; reduced: the reduced-order model of the paper preset (flutter_physics::rom, data/rom_paper.json), solver.time_step its step, other values than the paper&apos;s outside circuit.* and solver.* refused at initialization" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="PhysicsModel" start="1"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="solver.threads" valueReference="950" description="worker threads of this instance (0: automatic: $RAYON_NUM_THREADS if set, else one per core, at most 8); the importer&apos;s thread waits while they work; results are bit-identical for any count" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="64" start="0"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="excitation.force" valueReference="1000" description="total distributed force (+z) that starts the flutter, paper §3.2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" displayUnit="mN" min="-100" max="100" start="0.093" nominal="0.1"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="excitation.duration" valueReference="1001" description="duration of the starting force from t = 0, paper §3.2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="1000000" start="0.1"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="initial.tip_deflection" valueReference="1100" description="initial static deflection, released at rest, of the point at initial.deflection_position (the tip unless set), paper §3.1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="-10" max="10" start="0" nominal="0.01"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="initial.deflection_position" valueReference="1101" description="where the initial deflection is applied (a vertical point load there, removed at t = 0), from the root along the undeformed beam, in (0, beam.length]; the paper&apos;s Fig. 8 applies it at the centre; the start value of the presets other than free_vibration is the tip (beam.length; left at it, it follows the tip of any beam.length)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" max="10" start="0.13"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies="3"/>
      <Unknown index="7" dependencies="2"/>
      <Unknown index="8" dependencies="2 3"/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4" dependencies="1 2 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98"/>
      <Unknown index="5" dependencies="1 2 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98"/>
      <Unknown index="6" dependencies="1 2 3 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98"/>
      <Unknown index="7" dependencies="1 2 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98"/>
      <Unknown index="8" dependencies="1 2 3 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98"/>
      <Unknown index="9" dependencies="1 2 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98"/>
      <Unknown index="10" dependencies="1 2 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98"/>
      <Unknown index="11" dependencies="1 2 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98"/>
      <Unknown index="12" dependencies="1 2 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98"/>
      <Unknown index="13" dependencies="1 2 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98"/>
      <Unknown index="14" dependencies="1 2 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98"/>
      <Unknown index="15" dependencies="1 2 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98"/>
      <Unknown index="16" dependencies="1 2 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98"/>
      <Unknown index="17" dependencies="1 2 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98"/>
      <Unknown index="18" dependencies="1 2 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98"/>
      <Unknown index="19" dependencies="1 2 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98"/>
      <Unknown index="20" dependencies="1 2 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98"/>
      <Unknown index="52" dependencies="21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
