within WheelGround;
package Joints "Ideal joints"
  extends WheelGround.Icons.Package;
  annotation (Documentation(info = "<html><p>Ideal (frictionless, massless) planar joints. A loop of joints and parts is closed simply by connecting it: planar frames carry no orientation object, so no loop-breaking element is needed.</p></html>"));
end Joints;
