within WheelGround.Examples;
model SliderCrank "Crank, connecting rod and slider: a closed kinematic loop"
  import SI = WheelGround.Units.SI;
  parameter SI.Length R = 0.1 "crank radius";
  parameter SI.Length L = 0.3 "connecting rod length";
  parameter SI.Mass m_crank = 1 "mass at the crank pin";
  parameter SI.Mass m_slider = 0.5 "slider mass";
  parameter SI.MomentOfInertia I_crank = 0.01 "crank inertia about its pivot (as a body at the pivot)";
  parameter SI.AngularVelocity w0 = 10 "initial crank speed";
  parameter SI.Acceleration g = 9.81 "gravitational acceleration";
  WheelGround.Parts.Fixed pivot "crank pivot at the origin";
  WheelGround.Joints.Revolute crank(stateSelect = StateSelect.prefer, phi(start = 0.3, fixed = true), w(start = w0, fixed = true)) "crank bearing";
  WheelGround.Parts.Body crankWheel(m = 0, I = I_crank, g = g) "crank inertia (at the pivot)";
  WheelGround.Parts.FixedTranslation crankArm(r = {R, 0}) "crank";
  WheelGround.Parts.Body crankPin(m = m_crank, I = 0, g = g) "mass at the crank pin";
  WheelGround.Joints.Revolute pin "crank pin";
  WheelGround.Parts.FixedTranslation rod(r = {L, 0}) "massless connecting rod";
  WheelGround.Joints.Revolute wristPin "wrist pin";
  WheelGround.Parts.Body slider(m = m_slider, I = 0, g = g) "slider";
  WheelGround.Joints.Prismatic guide(e = {1, 0}, s(start = R + L)) "slider guide along x";
  WheelGround.Parts.Fixed guideOrigin "origin of the guide";
  SI.Position x_exact "slider position from the closed-form kinematics";
  SI.Energy E "total energy (constant)";
equation
  connect(pivot.frame, crank.frame_a);
  connect(crank.frame_b, crankWheel.frame_a);
  connect(crank.frame_b, crankArm.frame_a);
  connect(crankArm.frame_b, crankPin.frame_a);
  connect(crankArm.frame_b, pin.frame_a);
  connect(pin.frame_b, rod.frame_a);
  connect(rod.frame_b, wristPin.frame_a);
  connect(wristPin.frame_b, slider.frame_a);
  connect(guideOrigin.frame, guide.frame_a);
  connect(guide.frame_b, wristPin.frame_b);
  x_exact = R * cos(crank.phi) + sqrt(L ^ 2 - (R * sin(crank.phi)) ^ 2);
  E = crankWheel.E_kin + crankPin.E_kin + crankPin.E_pot + slider.E_kin + slider.E_pot;
  annotation (
    experiment(StartTime = 0, StopTime = 2, Interval = 0.001, Tolerance = 1e-8),
    Documentation(info = "<html><p>A vertical-plane slider-crank without friction or drive: one
degree of freedom, closed loop pivot - crank - rod - slider - guide. The slider position must equal
<code>R cos(phi) + sqrt(L^2 - R^2 sin(phi)^2)</code> at every instant and the energy must stay
constant; the test suite checks both.</p></html>"));
end SliderCrank;
