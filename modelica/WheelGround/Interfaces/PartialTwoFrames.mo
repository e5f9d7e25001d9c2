within WheelGround.Interfaces;
partial model PartialTwoFrames "Component with two frames"
  WheelGround.Interfaces.Frame_a frame_a "first frame"
    annotation (Placement(transformation(extent = {{-120, -20}, {-80, 20}})));
  WheelGround.Interfaces.Frame_b frame_b "second frame"
    annotation (Placement(transformation(extent = {{80, -20}, {120, 20}})));
  annotation (
    Icon(coordinateSystem(preserveAspectRatio = true, extent = {{-100, -100}, {100, 100}}), graphics = {
      Text(extent = {{-150, 110}, {150, 150}}, textString = "%name", textColor = {0, 0, 255})}),
    Documentation(info = "<html><p>Base of the joints, fixed translations and force elements: frame_a (filled) on the left, frame_b (open) on the right, the instance name above.</p></html>"));
end PartialTwoFrames;
