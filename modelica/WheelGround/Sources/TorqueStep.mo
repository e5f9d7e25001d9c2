within WheelGround.Sources;
model TorqueStep "Torque that steps from a preload to a final value"
  extends WheelGround.Interfaces.PartialRelativeTorque;
  parameter WheelGround.Units.SI.Torque T0 "preload torque, before t_on";
  parameter WheelGround.Units.SI.Torque T1 "torque from t_on on";
  parameter WheelGround.Units.SI.Time t_on "time of the step";
equation
  tau = if time < t_on then T0 else T1;
  annotation (
    defaultComponentName = "motor",
    Icon(coordinateSystem(preserveAspectRatio = true, extent = {{-100, -100}, {100, 100}}), graphics = {
      Line(points = {{-40, -60}, {-5, -60}, {-5, -30}, {40, -30}}, color = {0, 0, 127}, thickness = 0.5)}),
    Documentation(info = "<html><p><code>tau = T0</code> before <code>t_on</code>, <code>T1</code> after: the step input of Wilhelm et al. (2007), Figs. 5 and 6.</p></html>"));
end TorqueStep;
