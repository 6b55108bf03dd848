<?xml version="1.0" encoding="UTF-8"?>
<WindowElement xmlns="http://windows.lbl.gov">
<WindowElementType>System</WindowElementType>
<FileType>BSDF</FileType>
<Optical>
<Layer>
	<Material>
		<Name>x</Name>
		<Width>-1</Width>
		<Height>1</Height>
	</Material>

	<DataDefinition>
		<IncidentDataStructure>Columns</IncidentDataStructure>
		<AngleBasis>
			<AngleBasisName>LBNL/Klems Quarter</AngleBasisName>
		</AngleBasis>
	</DataDefinition>
</Layer>
</Optical>
</WindowElement>
