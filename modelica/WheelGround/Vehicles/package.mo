within WheelGround;
package Vehicles "Complete vehicle models"
  extends WheelGround.Icons.Package;
  annotation (Documentation(info = "<html><p>Vehicles assembled from the library's components, with the parameters of the published experiments as defaults. The <a href=\"modelica://WheelGround.Examples\">Examples</a> simulate them.</p></html>"));
end Vehicles;
