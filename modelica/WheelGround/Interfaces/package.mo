within WheelGround;
package Interfaces "Connectors and partial models"
  extends WheelGround.Icons.InterfacesPackage;
  annotation (Documentation(info = "<html>
<p>The planar frame connector (filled <code>Frame_a</code>, open <code>Frame_b</code>), the signal
connectors <code>RealInput</code>/<code>RealOutput</code> and the partial models that the
components extend.</p>
</html>"));
end Interfaces;
