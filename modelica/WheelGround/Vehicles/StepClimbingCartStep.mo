within WheelGround.Vehicles;
model StepClimbingCartStep "Step-climbing cart driven by a torque step"
  extends PartialStepClimbingCart;
  parameter WheelGround.Units.SI.Torque T1 = 3.92 "drive torque after the step";
  WheelGround.Sources.TorqueStep motor(T0 = T0, T1 = T1, t_on = t_on) "motor between wheel and cart"
    annotation (Placement(transformation(extent = {{-90, 70}, {-70, 90}})));
equation
  connect(tyre.frame_b, motor.frame_a)
    annotation (Line(points = {{-130, 40}, {-120, 40}, {-120, 80}, {-100, 80}, {-90, 80}}, color = {95, 95, 95}, thickness = 0.5));
  connect(axle.frame_b, motor.frame_b)
    annotation (Line(points = {{-70, 40}, {-60, 40}, {-60, 80}, {-70, 80}}, color = {95, 95, 95}, thickness = 0.5));
  T = motor.tau;
  annotation (
    Icon(coordinateSystem(preserveAspectRatio = true, extent = {{-100, -100}, {100, 100}}), graphics = {
      Text(extent = {{-60, 20}, {0, 0}}, textString = "step", textColor = {0, 0, 127})}),
    Documentation(info = "<html><p>The cart of <a href=\"modelica://WheelGround.Vehicles.PartialStepClimbingCart\">PartialStepClimbingCart</a> with the torque stepping from <code>T0</code> to <code>T1</code> at <code>t_on</code>.</p></html>"));
end StepClimbingCartStep;
