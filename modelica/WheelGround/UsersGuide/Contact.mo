within WheelGround.UsersGuide;
class Contact "Contact"
  extends WheelGround.Icons.Information;
  annotation (Documentation(info = "<html>
<p>The library is part of the pysim project (wheel-ground interaction of wheeled mobile
robots); questions and reports go to the project&apos;s issue tracker.</p>
</html>"));
end Contact;
