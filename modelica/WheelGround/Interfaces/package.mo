within WheelGround;
package Interfaces "Connectors and partial models"
  annotation (Documentation(info = "<html>
<p>The planar frame connector and the partial models that the components extend.</p>
</html>"));
end Interfaces;
