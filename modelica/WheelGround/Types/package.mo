within WheelGround;
package Types "Enumerations that select between model variants"
  extends WheelGround.Icons.TypesPackage;
  annotation (Documentation(info = "<html><p>Choices of contact and traction laws. Parameters of these types are structural: declare them with <code>annotation (Evaluate = true)</code>.</p></html>"));
end Types;
