within WheelGround;
package Forces "Force elements"
  extends WheelGround.Icons.Package;
  annotation (Documentation(info = "<html><p>Compliant elements acting between two frames.</p></html>"));
end Forces;
