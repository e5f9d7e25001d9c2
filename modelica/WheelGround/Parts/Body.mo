within WheelGround.Parts;
model Body "Rigid body with mass and inertia in uniform gravity"
  parameter WheelGround.Units.SI.Mass m(min = 0) "mass (> 0)";
  parameter WheelGround.Units.SI.MomentOfInertia I(min = 0) "moment of inertia about the centre of mass, z axis (> 0; a point mass is Parts.PointMass)";
  parameter WheelGround.Units.SI.Acceleration g = 9.81 "gravitational acceleration, acting along -y";
  parameter StateSelect stateSelect = StateSelect.default "state selection of position and angle";
  WheelGround.Interfaces.Frame_a frame_a "frame at the centre of mass"
    annotation (Placement(transformation(extent = {{-120, -20}, {-80, 20}})));
  WheelGround.Units.SI.Position x(stateSelect = stateSelect) "x of the centre of mass";
  WheelGround.Units.SI.Position y(stateSelect = stateSelect) "y of the centre of mass";
  WheelGround.Units.SI.Angle phi(stateSelect = stateSelect) "angle of the body";
  WheelGround.Units.SI.Velocity vx(stateSelect = stateSelect) "velocity of the centre of mass, x";
  WheelGround.Units.SI.Velocity vy(stateSelect = stateSelect) "velocity of the centre of mass, y";
  WheelGround.Units.SI.AngularVelocity w(stateSelect = stateSelect) "angular velocity";
  WheelGround.Units.SI.Acceleration ax "acceleration, x";
  WheelGround.Units.SI.Acceleration ay "acceleration, y";
  WheelGround.Units.SI.AngularAcceleration z "angular acceleration";
  WheelGround.Units.SI.Energy E_kin "kinetic energy";
  WheelGround.Units.SI.Energy E_pot "potential energy in gravity, zero at y = 0";
equation
  assert(m > 0, "Body: the mass m must be > 0 (a massless frame needs no Body)");
  assert(I > 0, "Body: the inertia I must be > 0 (use Parts.PointMass for a point mass)");
  x = frame_a.x;
  y = frame_a.y;
  phi = frame_a.phi;
  vx = der(x);
  vy = der(y);
  w = der(phi);
  ax = der(vx);
  ay = der(vy);
  z = der(w);
  m * ax = frame_a.fx;
  m * ay = frame_a.fy - m * g;
  I * z = frame_a.t;
  E_kin = 0.5 * m * (vx ^ 2 + vy ^ 2) + 0.5 * I * w ^ 2;
  E_pot = m * g * y;
  annotation (
    defaultComponentName = "body",
    Icon(coordinateSystem(preserveAspectRatio = true, extent = {{-100, -100}, {100, 100}}), graphics = {
      Rectangle(extent = {{-100, 30}, {-10, -30}}, lineColor = {0, 24, 48}, fillColor = {0, 127, 255},
        fillPattern = FillPattern.HorizontalCylinder),
      Ellipse(extent = {{-50, 70}, {90, -70}}, lineColor = {0, 24, 48}, fillColor = {0, 127, 255},
        fillPattern = FillPattern.Sphere),
      Text(extent = {{-150, 110}, {150, 150}}, textString = "%name", textColor = {0, 0, 255}),
      Text(extent = {{-150, -80}, {150, -110}}, textString = "m=%m", textColor = {0, 0, 0})}),
    Documentation(info = "<html><p>Newton-Euler equations of a planar rigid body whose frame sits at its centre of mass. Gravity acts along the world's -y axis. The body's energies are outputs for energy-balance checks. Mass and inertia must be positive; a body without rotational inertia is a <a href=\"modelica://WheelGround.Parts.PointMass\">PointMass</a>.</p></html>"));
end Body;
