within WheelGround.Parts;
model Fixed "Frame fixed in the world"
  parameter WheelGround.Units.SI.Position r[2] = {0, 0} "position of the frame in the world frame";
  parameter WheelGround.Units.SI.Angle phi = 0 "angle of the frame";
  WheelGround.Interfaces.Frame_b frame "the fixed frame"
    annotation (Placement(transformation(extent = {{80, -20}, {120, 20}})));
equation
  frame.x = r[1];
  frame.y = r[2];
  frame.phi = phi;
  annotation (
    defaultComponentName = "fixed",
    Icon(coordinateSystem(preserveAspectRatio = true, extent = {{-100, -100}, {100, 100}}), graphics = {
      Line(points = {{-80, -80}, {-80, 80}}, color = {0, 0, 0}, thickness = 0.5),
      Line(points = {{-80, 0}, {80, 0}}, color = {95, 95, 95}, thickness = 0.5),
      Line(points = {{-80, 80}, {-100, 60}}), Line(points = {{-80, 40}, {-100, 20}}),
      Line(points = {{-80, 0}, {-100, -20}}), Line(points = {{-80, -40}, {-100, -60}}),
      Text(extent = {{-150, -90}, {150, -130}}, textString = "%name", textColor = {0, 0, 255})}),
    Documentation(info = "<html><p>A frame at a fixed position and angle in the world (ground, step corner, guide rail).</p></html>"));
end Fixed;
