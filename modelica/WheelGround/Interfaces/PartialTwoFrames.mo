within WheelGround.Interfaces;
partial model PartialTwoFrames "Component with two frames"
  Frame_a frame_a "first frame";
  Frame_b frame_b "second frame";
  annotation (Documentation(info = "<html><p>Base of the joints, fixed translations and force elements.</p></html>"));
end PartialTwoFrames;
