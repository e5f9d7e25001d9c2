within WheelGround;
package Parts "Rigid parts: fixed frame, fixed translation, body, point mass, free wheel"
  extends WheelGround.Icons.Package;
  annotation (Documentation(info = "<html><p>Rigid elements of planar multibody models.</p></html>"));
end Parts;
