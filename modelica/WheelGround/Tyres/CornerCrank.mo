within WheelGround.Tyres;
model CornerCrank "Radial spring-damper tyre pinned at the step corner, carrying the wheel frame"
  extends WheelGround.Interfaces.PartialTwoFrames;
  parameter WheelGround.Units.SI.Length r "undeformed tyre radius";
  parameter WheelGround.Units.SI.TranslationalSpringConstant k "radial stiffness at the corner";
  parameter WheelGround.Units.SI.TranslationalDampingConstant d "radial damping at the corner";
  parameter WheelGround.Units.SI.Angle th_start = 2 "start value (guess) of the crank angle"
    annotation (Dialog(tab = "Initialization"));
  parameter WheelGround.Units.SI.Length c_start = 0 "start value (guess) of the compression"
    annotation (Dialog(tab = "Initialization"));
  WheelGround.Joints.Revolute pin(final stateSelect = StateSelect.prefer, phi(start = th_start)) "the wheel pivots about the corner"
    annotation (Placement(transformation(extent = {{-60, 20}, {-40, 40}})));
  WheelGround.Joints.Prismatic slide(final n = {1, 0}, final stateSelect = StateSelect.prefer, s(start = r - c_start)) "radial tyre deflection along the crank"
    annotation (Placement(transformation(extent = {{10, 20}, {30, 40}})));
  WheelGround.Forces.LineSpringDamper spring(final k = k, final d = d, final s_0 = r) "radial tyre compliance"
    annotation (Placement(transformation(extent = {{-20, -50}, {0, -30}})));
  WheelGround.Units.SI.Angle th "angle of the line corner -> wheel centre against the world x axis";
  WheelGround.Units.SI.Length c "radial tyre compression (r minus the corner-to-centre distance)";
  WheelGround.Units.SI.Force F_N "normal force of the corner on the tyre, along corner -> centre";
  WheelGround.Units.SI.Energy E_spring "elastic energy of the radial tyre spring";
equation
  connect(frame_a, pin.frame_a)
    annotation (Line(points = {{-100, 0}, {-90, 0}, {-90, 30}, {-70, 30}, {-60, 30}}, color = {95, 95, 95}, thickness = 0.5));
  connect(pin.frame_b, slide.frame_a)
    annotation (Line(points = {{-40, 30}, {10, 30}}, color = {95, 95, 95}, thickness = 0.5));
  connect(slide.frame_b, frame_b)
    annotation (Line(points = {{30, 30}, {40, 30}, {40, 0}, {90, 0}, {100, 0}}, color = {95, 95, 95}, thickness = 0.5));
  connect(frame_a, spring.frame_a)
    annotation (Line(points = {{-100, 0}, {-90, 0}, {-90, -40}, {-30, -40}, {-20, -40}}, color = {95, 95, 95}, thickness = 0.5));
  connect(frame_b, spring.frame_b)
    annotation (Line(points = {{100, 0}, {90, 0}, {90, -40}, {10, -40}, {0, -40}}, color = {95, 95, 95}, thickness = 0.5));
  th = frame_b.phi;
  c = r - slide.s;
  F_N = -spring.f;
  E_spring = spring.E_spring;
  assert(F_N >= 0, "CornerCrank: the corner would pull the tyre (tensile normal force): the wheel leaves the corner, which this model does not describe", AssertionLevel.warning);
  annotation (
    defaultComponentName = "tyre",
    Icon(coordinateSystem(preserveAspectRatio = true, extent = {{-100, -100}, {100, 100}}), graphics = {
      Polygon(points = {{-10, -30}, {80, -30}, {80, -90}, {-10, -90}, {-10, -30}}, lineColor = {0, 0, 0},
        fillColor = {175, 175, 175}, fillPattern = FillPattern.Backward),
      Polygon(points = {{-80, -60}, {-10, -60}, {-10, -90}, {-80, -90}, {-80, -60}}, lineColor = {0, 0, 0},
        fillColor = {175, 175, 175}, fillPattern = FillPattern.Backward),
      Ellipse(extent = {{-90, 50}, {10, -50}}, lineColor = {0, 0, 0}, lineThickness = 0.5),
      Ellipse(extent = {{-46, 6}, {-34, -6}}, lineColor = {0, 0, 0}, fillColor = {0, 0, 0},
        fillPattern = FillPattern.Solid),
      Line(points = {{-10, -30}, {-17, -23}, {-27, -27}, {-21, -17}, {-31, -21}, {-25, -11}, {-33, -7}, {-40, 0}},
        color = {0, 0, 0}),
      Line(points = {{-80, 0}, {-40, 0}}, color = {95, 95, 95}, thickness = 0.5),
      Line(points = {{-40, 0}, {80, 0}}, color = {95, 95, 95}, thickness = 0.5, pattern = LinePattern.Dash)}),
    Diagram(coordinateSystem(preserveAspectRatio = true, extent = {{-100, -100}, {100, 100}})),
    Documentation(info = "<html>
<p>The \"crank\" of the Dymola model of Wilhelm et al. (2007), Fig. 3: a massless link pinned at
the step corner (frame_a) whose length is the distance from the corner to the wheel centre
(frame_b), <code>R = r - c</code>, with a linear spring-damper (<code>k</code>, <code>d</code>)
against the compression <code>c</code>. The wheel frame frame_b points along the line
corner -&gt; centre: a wheel rolling on a corner without slipping turns with that line, so a
drive torque between this frame and the cart does the work <code>T (d al - d th)</code> of the
paper's eqs. (12)-(13).</p>
<p>Valid while the tyre touches the corner (the climbing phase): a tyre cannot be pulled by the
corner, so the model asserts at warning level when the normal force <code>F_N</code> would become
tensile (the wheel would leave the corner, which it does not describe). The start values
<code>th_start</code>, <code>c_start</code> are guesses for the crank angle and compression.</p>
</html>"));
end CornerCrank;
