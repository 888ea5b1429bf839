<?xml version="1.0" encoding="utf-8"?>
<!-- Media references that change nothing, in Mitsuba 0.6 syntax: a glass sphere whose interior
     is a homogeneous medium that neither absorbs nor scatters, and a camera in a medium of
     density 0, named by a <ref>; both are dropped, as they leave the image as it is. -->
<scene version="0.6.0">
	<integrator type="volpath">
		<integer name="maxDepth" value="8"/>
	</integrator>

	<medium type="homogeneous" id="clear-air">
		<float name="density" value="0"/>
		<rgb name="sigmaS" value="1"/>
		<phase type="isotropic"/>
	</medium>

	<sensor type="perspective">
		<float name="fov" value="40"/>
		<transform name="toWorld">
			<lookat origin="0, 1, 4" target="0, 0.5, 0" up="0, 1, 0"/>
		</transform>
		<ref name="exterior" id="clear-air"/>
		<sampler type="independent">
			<integer name="sampleCount" value="4"/>
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="32"/>
			<integer name="height" value="24"/>
			<rfilter type="box"/>
		</film>
	</sensor>

	<shape type="sphere">
		<point name="center" x="0" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<bsdf type="dielectric">
			<string name="intIOR" value="water"/>
		</bsdf>
		<medium type="homogeneous" name="interior">
			<rgb name="sigmaA" value="0"/>
			<rgb name="sigmaS" value="0"/>
		</medium>
	</shape>

	<shape type="rectangle">
		<transform name="toWorld">
			<rotate x="1" angle="-90"/>
			<scale value="3"/>
		</transform>
		<bsdf type="diffuse"/>
	</shape>

	<emitter type="point">
		<point name="position" x="0" y="3" z="1"/>
		<rgb name="intensity" value="10"/>
	</emitter>
</scene>
