within WheelGround.Tyres;
model CornerCrank "Radial spring-damper tyre pinned at the step corner, carrying the wheel frame"
  extends WheelGround.Interfaces.PartialTwoFrames;
  parameter WheelGround.Units.SI.Length r "undeformed tyre radius";
  parameter WheelGround.Units.SI.TranslationalSpringConstant k "radial stiffness at the corner";
  parameter WheelGround.Units.SI.TranslationalDampingConstant d "radial damping at the corner";
  parameter WheelGround.Units.SI.Angle th_start = 2 "start value (guess) of the crank angle";
  WheelGround.Joints.Revolute pin(stateSelect = StateSelect.prefer, phi(start = th_start)) "the wheel pivots about the corner";
  WheelGround.Joints.Prismatic slide(e = {1, 0}, stateSelect = StateSelect.prefer, s(start = r)) "radial tyre deflection along the crank";
  WheelGround.Forces.LineSpringDamper spring(k = k, d = d, s_0 = r) "radial tyre compliance";
  WheelGround.Units.SI.Angle th "angle of the line corner -> wheel centre against the world x axis";
  WheelGround.Units.SI.Length c "radial tyre compression (r minus the corner-to-centre distance)";
  WheelGround.Units.SI.Force F_N "normal force of the corner on the tyre, along corner -> centre";
  WheelGround.Units.SI.Energy E_spring "elastic energy of the radial tyre spring";
equation
  connect(frame_a, pin.frame_a);
  connect(pin.frame_b, slide.frame_a);
  connect(slide.frame_b, frame_b);
  connect(frame_a, spring.frame_a);
  connect(frame_b, spring.frame_b);
  th = frame_b.phi;
  c = r - slide.s;
  F_N = -spring.f;
  E_spring = spring.E_spring;
  annotation (Documentation(info = "<html>
<p>The \"crank\" of the Dymola model of Wilhelm et al. (2007), Fig. 3: a massless link pinned at
the step corner (frame_a) whose length is the distance from the corner to the wheel centre
(frame_b), <code>R = r - c</code>, with a linear spring-damper (<code>k</code>, <code>d</code>)
against the compression <code>c</code>. The wheel frame frame_b points along the line
corner -&gt; centre: a wheel rolling on a corner without slipping turns with that line, so a
drive torque between this frame and the cart does the work <code>T (d al - d th)</code> of the
paper's eqs. (12)-(13).</p>
<p>Valid while the tyre touches the corner (the climbing phase); it does not model the wheel
leaving the corner.</p>
</html>"));
end CornerCrank;
