within WheelGround.Parts;
model FreeWheel "Wheel that spins about its centre: spin inertia, mass carried by the vehicle body"
  import SI = WheelGround.Units.SI;
  parameter SI.MomentOfInertia J(min = 0) "spin inertia of the wheel with what turns with it (> 0)";
  parameter StateSelect stateSelect = StateSelect.default "state selection of the spin angle and rate";
  WheelGround.Interfaces.Frame_a frame_a "wheel centre; the frame turns with the wheel"
    annotation (Placement(transformation(extent = {{-120, -20}, {-80, 20}})));
  SI.Angle phi(stateSelect = stateSelect) "spin angle, clockwise positive (a wheel rolling to the right turns positive)";
  SI.AngularVelocity w(stateSelect = stateSelect) "der(phi), clockwise positive";
  SI.AngularAcceleration z "der(w)";
  SI.Energy E_kin "kinetic energy of the spin";
equation
  assert(J > 0, "FreeWheel: the spin inertia J must be > 0");
  phi = -frame_a.phi;
  w = der(phi);
  z = der(w);
  // the translational mass of the wheel is part of the body it is mounted on: no net force
  frame_a.fx = 0;
  frame_a.fy = 0;
  J * z = -frame_a.t;
  E_kin = 0.5 * J * w ^ 2;
  annotation (
    defaultComponentName = "wheel",
    Icon(coordinateSystem(preserveAspectRatio = true, extent = {{-100, -100}, {100, 100}}), graphics = {
      Line(points = {{-80, 0}, {0, 0}}, color = {95, 95, 95}, thickness = 0.5),
      Ellipse(extent = {{-70, 70}, {70, -70}}, lineColor = {0, 0, 0}, fillColor = {64, 64, 64},
        fillPattern = FillPattern.Solid),
      Ellipse(extent = {{-40, 40}, {40, -40}}, lineColor = {0, 0, 0}, fillColor = {192, 192, 192},
        fillPattern = FillPattern.Solid),
      Line(points = {{0, 0}, {0, 40}}, color = {0, 0, 0}, thickness = 0.5),
      Line(points = {{-50, 80}, {0, 92}, {50, 80}}, color = {0, 0, 0}, arrow = {Arrow.None, Arrow.Filled}, smooth = Smooth.Bezier),
      Text(extent = {{-150, 110}, {150, 140}}, textString = "%name", textColor = {0, 0, 255}),
      Text(extent = {{-150, -80}, {150, -110}}, textString = "J=%J", textColor = {0, 0, 0})}),
    Documentation(info = "<html>
<p>The climbing wheel of the free-wheel cart: a disc that turns about its centre with the spin
inertia <code>J</code>, <code>J der(w) = -frame_a.t</code>. Its frame sits at the wheel centre and
turns with the wheel, so contact elements (<a href=\"modelica://WheelGround.Tyres.FrictionCorner\">Tyres.FrictionCorner</a>),
the axle joint to the vehicle and a motor between wheel and vehicle all connect to it. The spin
angle <code>phi</code> counts clockwise, the sense in which a wheel turns when it rolls in the
world's +x direction. The wheel's mass is not modelled here: it is part of the vehicle body that
carries the axle (as in Wilhelm et al. 2007, whose wheel is massless), so the frame passes forces
through and only the spin has inertia.</p>
</html>"));
end FreeWheel;
